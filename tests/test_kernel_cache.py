"""The kernels' numba cache follows their sources (numba alone does not see callee edits)."""

import shutil

from flexmech import kernel_cache


def test_an_edit_of_any_kernel_source_moves_the_cache_folder(tmp_path, monkeypatch):
    for name in kernel_cache.KERNEL_SOURCES:
        shutil.copy(kernel_cache.HERE / name, tmp_path / name)
    monkeypatch.setattr(kernel_cache, "HERE", tmp_path)
    before = kernel_cache.digest()
    (tmp_path / "lumped.py").write_text((tmp_path / "lumped.py").read_text() + "\n# edited\n")
    assert kernel_cache.digest() != before


def test_the_cache_folder_is_under_numba_cache_dir_when_set(tmp_path, monkeypatch):
    import numba

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    before = numba.config.CACHE_DIR
    with kernel_cache.kernel_cache_dir():
        assert numba.config.CACHE_DIR == str(tmp_path / f"flexmech-kernels-{kernel_cache.digest()}")
    assert numba.config.CACHE_DIR == before
