"""A missing optional dependency is one line naming the extra that installs it."""

from __future__ import annotations

import pytest

from likeme.base.extras import MissingExtraError, require
from likeme.core import LikemeError


def test_require_returns_the_module():
    import json

    assert require("json", extra="x", what="y") is json


def test_missing_module_names_the_extra():
    with pytest.raises(MissingExtraError) as info:
        require("likeme_no_such_module", extra="ros", what="likeme import-bag")
    msg = str(info.value)
    assert isinstance(info.value, LikemeError) and "\\n" not in msg
    assert msg == ("likeme import-bag needs 'likeme_no_such_module', which is not installed; "
                   "install the 'ros' extra: pip install 'likeme[ros]'")
