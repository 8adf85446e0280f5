"""The eyes: RGB-D frames -> objects, their table states and the kind of demonstration.

Pipeline (paper III-B, III-C): depth background subtraction (Background), HSV skin model
(SkinModel), hand removal and object blobs (segment), centroid / grasp box / state
(detect -> Detection), touching objects split apart (merge), identities across frames
(Tracker), a demonstration summary (watch -> Watch of ObjectTrack) and the tuning picture
(overlay). Frame folders: save_recording / load_recording. Known-answer frames without a
camera: likeme.perception.synthetic.
"""

from likeme.perception.background import Background
from likeme.perception.frames import Camera, Frame, look_at, validate_frame
from likeme.perception.overlay import Overlay, overlay
from likeme.perception.recording import Recording, load_recording, read_frame, save_recording
from likeme.perception.segment import Segmentation, UnusableFrameError, segment
from likeme.perception.skin import SkinModel
from likeme.perception.state import Detection, detect
from likeme.perception.track import Tracker
from likeme.perception.watch import LIFT_THRESHOLD, MOVE_THRESHOLD, ObjectTrack, Watch, watch

__all__ = [
    "Camera", "Frame", "look_at", "validate_frame",
    "Recording", "load_recording", "save_recording", "read_frame",
    "Background", "SkinModel",
    "Segmentation", "UnusableFrameError", "segment",
    "Detection", "detect",
    "Tracker", "ObjectTrack", "Watch", "watch", "LIFT_THRESHOLD", "MOVE_THRESHOLD",
    "overlay", "Overlay",
]
