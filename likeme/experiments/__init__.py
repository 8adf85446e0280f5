"""The paper's figures and table from any model or log: Fig. 5, Fig. 6 (a-c), Table I
predicted and executed, and an HTML report comparing them with the paper."""

from likeme.experiments.executed import DemoRun, ExecutedTable, executed_table
from likeme.experiments.figures import fig5, fig6
from likeme.experiments.paper import PaperTable, paper_table
from likeme.experiments.report import ReportContents, write_report
from likeme.experiments.reproduce import ReproduceResult, model_from, reproduce
from likeme.experiments.settings import ReproduceSettings, StudySettings
from likeme.experiments.table1 import predicted_table, write_table1

__all__ = [
    "DemoRun", "ExecutedTable", "PaperTable", "ReportContents", "ReproduceResult",
    "ReproduceSettings", "StudySettings", "executed_table", "fig5", "fig6", "model_from",
    "paper_table", "predicted_table", "reproduce", "write_report", "write_table1",
]
