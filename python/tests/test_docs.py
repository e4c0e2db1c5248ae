"""Every ```python example of docs/python.md runs, as from the repository's root (in a
temporary folder with examples/ linked in, so that what they write stays out of the tree)."""
import os
import re

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DOC = os.path.join(ROOT, 'docs', 'python.md')
BLOCKS = re.findall(r'```python\n(.*?)```', open(DOC).read(), re.S)


def test_the_doc_has_examples():
    assert len(BLOCKS) >= 4


@pytest.mark.parametrize('code', BLOCKS, ids=[f'block{i + 1}' for i in range(len(BLOCKS))])
def test_example_runs(code, monkeypatch, capsys, tmp_path):
    os.symlink(os.path.join(ROOT, 'examples'), tmp_path / 'examples')
    monkeypatch.chdir(tmp_path)
    exec(compile(code, DOC, 'exec'), {'__name__': '__doc_example__'})
    assert capsys.readouterr().out  # every example prints what it shows
