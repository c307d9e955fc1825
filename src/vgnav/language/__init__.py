"""The task specification language (MODEL.md 7): syntax, parser, printer; the runtime is :mod:`vgnav.language.runtime`."""

from vgnav.language.parser import TaskSyntaxError, parse_definitions, parse_expression
from vgnav.language.syntax import Call, Definition, Landmark, Name, Number, Parallel, Sequence, to_text

# the paper's three definitions, as MODEL.md 7 corrects them
PAPER_DEFINITIONS = """\
InitServo(door_i)        := Search(s) || ServoC
Servo(s, s_d)            := Track(s_d, s) || ServoM || ServoC
RelPosition(door_i, s_d) := InitServo(door_i)(s) : Servo(s, s_d)
"""

__all__ = ["TaskSyntaxError", "parse_definitions", "parse_expression", "to_text", "Call", "Definition",
           "Landmark", "Name", "Number", "Parallel", "Sequence", "PAPER_DEFINITIONS"]
