"""The error contract on the regression corpus of hostile inputs (``tests/hostile.py``, issue 13): each bad
input exits 2 with one line on stderr that names the file or argument and what is wrong, prints nothing on
stdout and leaves no output file; a valid one is not refused. (Times and memory: benchmarks/hostile_inputs.py.)"""

import pytest

from hostile import CASES
from vgnav.cli import main


@pytest.mark.parametrize("case", [c for c in CASES if not c.slow], ids=lambda c: c.name)
def test_the_contract(case, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    argv, outputs = case.make(tmp_path)
    capsys.readouterr()
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == case.expect, err
    if case.expect == 2:
        assert out == "" and err.count("\n") == 1 and err.startswith("vgnav: error: "), err
        assert case.message in err, err
        assert len(err) < 600  # a line, not a dump of the input
        for name in outputs:
            assert not (tmp_path / name).exists(), name
