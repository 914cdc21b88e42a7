"""Errors say which argument and what was wrong (issue 16); file errors are Python's own
FileNotFoundError / PermissionError / IsADirectoryError with errno and filename."""

import errno
import os
import pickle

import numpy as np
import pytest

import porient


def pts(n, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(0, 500, (n, 2)), rng.uniform(0, 500, (n, 2))


@pytest.mark.parametrize("call,match", [
    (lambda a, b: porient.ransac_fundamental(a[:5], b[:5]),
     r"ransac_fundamental: x1: 5 points, the 7-point solver needs 7"),
    (lambda a, b: porient.ransac_essential(a[:4], b[:4], np.eye(3), np.eye(3)),
     r"x1: 4 points, the 5-point solver needs 5"),
    (lambda a, b: porient.ransac_trifocal(a[:6], b[:6], a[:6]),
     r"x1: 6 points, the linear 7-triplet solver needs 7"),
    (lambda a, b: porient.ransac_dlt(a[:5], np.hstack([b[:5], b[:5, :1]])),
     r"x: 5 points, the 6-point DLT needs 6"),
    (lambda a, b: porient.fundamental_8pt(a[:7], b[:7]),
     r"fundamental_8pt: x1: 7 points, the 8-point algorithm needs 8"),
    (lambda a, b: porient.dlt(a[:5], np.hstack([b[:5], b[:5, :1]])),
     r"dlt: x: 5 points, the DLT needs 6"),
    (lambda a, b: porient.essential_8pt(a[:3], b[:3]), r"x1: 3 points, the 8-point"),
    (lambda a, b: porient.refine_fundamental(a[:7], b[:7], np.eye(3)),
     r"x1: 7 points, the weighted 8-point refit needs 8"),
])
def test_too_few_names_the_argument_and_the_need(call, match):
    a, b = pts(20)
    with pytest.raises(porient.TooFewError, match=match):
        call(a, b)


def test_7pt_and_5pt_need_exactly():
    a, b = pts(8)
    with pytest.raises(porient.InvalidArgumentError, match="x1: 8 points, the 7-point solver "
                                                           "needs exactly 7"):
        porient.fundamental_7pt(a, b)
    with pytest.raises(porient.InvalidArgumentError, match="x1: 8 points, the 5-point solver "
                                                           "needs exactly 5"):
        porient.essential_5pt(a, b)


@pytest.mark.parametrize("option,value,match", [
    ("threshold", -1, r"threshold: must be > 0 and finite, got -1"),
    ("threshold", float("nan"), r"threshold: must be > 0 and finite, got nan"),
    ("confidence", 1.0, r"confidence: must be in \(0, 1\), got 1.0"),
    ("max_iterations", -3, r"max_iterations: must be ≥ 0"),
    ("scoring", 7, r"scoring: must be SCORE_MSAC"),
    ("mestimator", 9, r"mestimator: must be one of MEST_NONE"),
    ("mestimator_scale", -0.5, r"mestimator_scale: must be ≥ 0"),
])
def test_options_named_with_their_value(option, value, match):
    a, b = pts(20)
    with pytest.raises(porient.InvalidArgumentError, match=match):
        porient.ransac_fundamental(a, b, **{option: value})


def test_refine_options_named():
    a, b = pts(20)
    with pytest.raises(porient.InvalidArgumentError, match=r"c: must be > 0 and finite, got -1"):
        porient.refine_fundamental(a, b, np.eye(3), c=-1)
    with pytest.raises(porient.InvalidArgumentError, match=r"iterations: must be ≥ 1, got 0"):
        porient.refine_dlt(a, np.hstack([b, b[:, :1]]), np.eye(3, 4), iterations=0)


def test_row_counts_named():
    a, b = pts(20)
    with pytest.raises(porient.InvalidArgumentError,
                       match=r"x1, x2: 20 and 19 points, they must be as many"):
        porient.ransac_fundamental(a, b[:19])
    with pytest.raises(porient.InvalidArgumentError, match=r"x, X: 20 and 19 points"):
        porient.dlt(a, np.hstack([b, b[:, :1]])[:19])
    with pytest.raises(porient.InvalidArgumentError, match=r"x1, x2, x3: 20, 20 and 18 points"):
        porient.ransac_trifocal(a, b, a[:18])
    with pytest.raises(porient.InvalidArgumentError, match=r"quality: 3 entries"):
        porient.ransac_fundamental(a, b, quality=[1, 2, 3])


def test_nonfinite_names_the_argument_and_the_row():
    a, b = pts(20)
    b[4, 1] = np.nan
    with pytest.raises(porient.NonFiniteError, match=r"ransac_fundamental: x2: row 4 is "):
        porient.ransac_fundamental(a, b)
    with pytest.raises(porient.NonFiniteError, match=r"fundamental_8pt: x2: row 4"):
        porient.fundamental_8pt(a, b)
    with pytest.raises(porient.NonFiniteError, match=r"dlt: X: row 4"):
        porient.dlt(a, np.hstack([a, b[:, 1:]]))
    F = np.eye(3)
    F[1, 2] = np.inf
    with pytest.raises(porient.NonFiniteError, match=r"epipoles_from_fundamental: F: entry 5 "):
        porient.epipoles_from_fundamental(F)
    with pytest.raises(porient.NonFiniteError, match=r"epipolar_line1: F: entry 5"):
        porient.epipolar_line1(F, a)
    q = np.ones(20)
    q[7] = np.inf
    with pytest.raises(porient.NonFiniteError, match=r"quality: entry 7 is inf"):
        porient.ransac_fundamental(a, a + 1, quality=q)


def test_errors_pickle_with_their_status():
    e = porient.TooFewError("x1: 5 points", 3)
    f = pickle.loads(pickle.dumps(e))
    assert type(f) is porient.TooFewError and str(f) == str(e) and f.status == 3


def test_file_errors_are_pythons_own(tmp_path):
    missing = tmp_path / "missing.pcam"
    with pytest.raises(FileNotFoundError) as e:
        porient.read_cameras(missing)
    assert e.value.errno == errno.ENOENT and e.value.filename == str(missing)
    assert isinstance(e.value, porient.PorientIOError)  # still the library's I/O error
    assert str(e.value) == str(FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT),
                                                 str(missing)))
    with pytest.raises(IsADirectoryError) as e:
        porient.read_cameras(tmp_path)
    assert e.value.errno == errno.EISDIR
    cam = {"name": "a", "P": np.eye(3, 4)}
    with pytest.raises(FileNotFoundError) as e:
        porient.write_cameras(tmp_path / "no" / "dir.pcam", [cam])
    assert e.value.errno == errno.ENOENT and e.value.filename.endswith("dir.pcam")
    with pytest.raises(IsADirectoryError):
        porient.write_cameras(tmp_path, [cam])
    if os.geteuid() != 0:  # root may write anywhere
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        with pytest.raises(PermissionError) as e:
            porient.write_cameras(ro / "x.pcam", [cam])
        assert e.value.errno == errno.EACCES
    # the files the binding opens itself raise Python's own errors as they are
    with pytest.raises(FileNotFoundError):
        porient.read_vgg(missing)
