"""Task-function visual servoing: gains, rank checks, the servo task."""

from vgnav.servo.gain import AdaptiveGain, ConstantGain
from vgnav.servo.rank import RankReport, check_rank, require_full_rank
from vgnav.servo.task import DOF_NAMES, InteractionChoice, ServoCommand, ServoTask

__all__ = [
    "AdaptiveGain",
    "ConstantGain",
    "RankReport",
    "check_rank",
    "require_full_rank",
    "DOF_NAMES",
    "InteractionChoice",
    "ServoCommand",
    "ServoTask",
]
