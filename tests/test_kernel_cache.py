"""The kernels' numba cache follows their sources (numba alone does not see callee edits)."""

import shutil

from flexmech.core import cache


def test_an_edit_of_any_kernel_source_moves_the_cache_folder(tmp_path, monkeypatch):
    for path in cache.kernel_sources():
        target = tmp_path / path.relative_to(cache.HERE)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(path, target)
    monkeypatch.setattr(cache, "HERE", tmp_path)
    before = cache.digest()
    coupler = tmp_path / "slider_crank" / "coupler.py"
    coupler.write_text(coupler.read_text() + "\n# edited\n")
    assert cache.digest() != before


def test_the_cache_folder_is_under_numba_cache_dir_when_set(tmp_path, monkeypatch):
    import numba

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    before = numba.config.CACHE_DIR
    with cache.kernel_cache_dir():
        assert numba.config.CACHE_DIR == str(tmp_path / f"flexmech-kernels-{cache.digest()}")
    assert numba.config.CACHE_DIR == before
