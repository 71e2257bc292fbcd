"""Tests of ``frontview field``, ``frontview demo`` and the CLI shell."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from frontview.cli import _glue_negative_values, main


def test_field_prints_optimum_and_writes_png(tmp_path, capsys):
    out = tmp_path / "field.png"
    code = main(["field", "--d-opt", "2", "--sigma", "0.4", "--target", "0,0,90",
                 "--out", str(out), "--json", "--resolution", "41"])
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    assert result["position"] == pytest.approx([0.0, 2.0], abs=1e-12)
    assert result["score"] == pytest.approx(1.0)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_field_negative_coordinates_and_text_output(capsys):
    code = main(["field", "--d-opt", "2", "--sigma", "0.4",
                 "--target", "-1,0,90", "--target", "1,0,90"])
    assert code == 0
    text = capsys.readouterr().out
    assert "score: 0.871329" in text  # Fig. 3 reconstruction


def test_field_bad_input_exits_2(capsys):
    with pytest.raises(SystemExit) as info:
        main(["field", "--d-opt", "-2", "--sigma", "0.4", "--target", "0,0,0"])
    assert info.value.code == 2
    assert "argument --d-opt: expected a number > 0, got '-2'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as info:
        main(["field", "--d-opt", "2", "--sigma", "0.4", "--target", "0,0"])
    assert info.value.code == 2
    assert "expected X,Y,DEG" in capsys.readouterr().err


def test_failed_run_keeps_previous_output(tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    from frontview.errors import FrontviewError

    def broken(self, fname, **kwargs):  # writes half a file, then fails
        with open(fname, "wb") as fh:
            fh.write(b"half")
        raise FrontviewError("disk on fire")

    monkeypatch.setattr(Figure, "savefig", broken)
    out = tmp_path / "field.png"
    out.write_bytes(b"previous")
    code = main(["field", "--d-opt", "2", "--sigma", "0.4", "--target", "0,0,0",
                 "--out", str(out), "--resolution", "11"])
    assert code == 2
    assert out.read_bytes() == b"previous"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["field.png"]


def test_demo_writes_fig2_and_fig3(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path), "--figures-only"]) == 0
    assert (tmp_path / "fig2.png").stat().st_size > 1000
    assert (tmp_path / "fig3.png").stat().st_size > 1000
    assert "score 0.8713" in capsys.readouterr().out


def test_no_command_prints_help(capsys):
    assert main([]) == 2
    assert "COMMAND" in capsys.readouterr().out


def test_glue_negative_values():
    assert _glue_negative_values(["--target", "-1,0,90", "-h"]) == ["--target=-1,0,90", "-h"]
    assert _glue_negative_values(["--x=1", "-2"]) == ["--x=1", "-2"]


def test_python_dash_m_entry_point():
    proc = subprocess.run([sys.executable, "-m", "frontview", "--version"],
                          capture_output=True, text=True, check=True)
    assert proc.stdout.startswith("frontview ")


@pytest.mark.parametrize(("args", "message"), [
    # degrees on the command line: echoed in degrees, as typed
    (["--fov", "400"], "argument --fov: expected degrees in (0, 360], got '400'"),
    (["--facing-offset", "200"], "argument --facing-offset: expected degrees in [-180, 180]"),
    (["--sigma", "abc"], "argument --sigma: expected a number > 0, got 'abc'"),
    (["--resolution", "1"], "argument --resolution: expected an integer >= 2, got '1'"),
])
def test_field_option_errors_name_the_option(capsys, args, message):
    argv = ["field", "--d-opt", "2", "--sigma", "0.4", "--target", "0,0,90", *args]
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize(("name", "magic"), [("f.pdf", b"%PDF"), ("f.svg", b"<?xm"),
                                             ("f.png", b"\x89PNG")])
def test_field_writes_pdf_svg_png(tmp_path, name, magic):
    out = tmp_path / name
    assert main(["field", "--d-opt", "2", "--sigma", "0.4", "--target", "0,0,90",
                 "--out", str(out), "--resolution", "21"]) == 0
    assert out.read_bytes()[:4] == magic


def test_field_out_needs_an_existing_folder_and_a_known_suffix(tmp_path, capsys):
    base = ["field", "--d-opt", "2", "--sigma", "0.4", "--target", "0,0,90"]
    assert main([*base, "--out", str(tmp_path / "typo" / "f.png")]) == 2
    assert "does not exist" in capsys.readouterr().err and not (tmp_path / "typo").exists()
    assert main([*base, "--out", str(tmp_path / "f.jpg")]) == 2
    assert "figure format must be one of png, pdf, svg" in capsys.readouterr().err


def test_demo_seed_and_out_errors(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["demo", "--seed", "-1", "--figures-only"])
    assert "argument --seed: expected an integer >= 0, got '-1'" in capsys.readouterr().err
    assert main(["demo", "--figures-only", "--out", str(tmp_path / "a" / "b")]) == 2
    assert not (tmp_path / "a").exists()
    assert main(["demo", "--figures-only", "--out", str(tmp_path / "figs"),
                 "--figure-format", "pdf"]) == 0
    assert sorted(p.name for p in (tmp_path / "figs").iterdir()) == ["fig2.pdf", "fig3.pdf"]
