"""Files users edit, saved by whatever editor: a BOM is read past, another encoding is
refused at the line and column of its first byte that is not UTF-8, by every reader."""

from __future__ import annotations

import zipfile

import pytest
from hypothesis import given
from hypothesis import strategies as st

from exmor.calibration import CalibrationError, load_profile
from exmor.khepera.twin.world_file import WorldError, load_world
from exmor.language.names_file import NamesFileError, load_names
from exmor.language.text import read_controller_text
from exmor.session.options import OptionsError, load_options
from exmor.session.replay_files import ReplayError, read_records
from exmor.text_file import BOM, NotUtf8Error, decode_text

WORLD = 'name = "Raum für Anfänger"\nwidth = 500\nheight = 400\n'
"""A world whose name a German teacher wrote: in Latin-1 the ü is byte 0xFC at 1:15."""


def test_a_bom_is_read_past_and_not_counted_in_the_column():
    assert decode_text(BOM + "a\r\nb".encode()) == "a\r\nb"
    assert decode_text(b"") == "" and decode_text(BOM) == ""
    with pytest.raises(NotUtf8Error) as caught:
        decode_text(BOM + b"// ok\n// f\xfcr")
    assert (caught.value.line, caught.value.column, caught.value.byte) == (2, 5, 0xFC)


def test_the_column_counts_characters_not_bytes():
    with pytest.raises(NotUtf8Error) as caught:
        decode_text("x = 'äöü' ".encode() + b"\xe9")  # three two-byte letters before it
    assert (caught.value.line, caught.value.column) == (1, 11)
    assert caught.value.message("f.toml") == ("f.toml:1:11: the file is not UTF-8 text "
                                              "(byte 0xE9 cannot be read): save it as "
                                              "plain UTF-8 text")


def test_a_rule_file_with_a_bom_and_latin1_is_refused_where_the_latin1_is(tmp_path):
    path = tmp_path / "goal.rules"
    path.write_bytes(BOM + b"// level: goal\r\n// Zielanfahrt f\xfcr Anf\xe4nger\r\n")
    text, problems = read_controller_text(path)
    assert text is None
    assert [(d.line, d.col, d.code) for d in problems] == [(2, 17, "not-utf8")]
    assert "byte 0xFC" in problems[0].message  # the ü, not the t three bytes before it


def test_a_world_saved_with_a_bom_loads_and_one_in_latin1_is_refused_at_its_place(tmp_path):
    path = tmp_path / "room.toml"
    path.write_bytes(BOM + WORLD.encode())
    assert load_world(path).name == "Raum für Anfänger"
    path.write_bytes(WORLD.encode("latin-1"))
    with pytest.raises(WorldError) as caught:
        load_world(path)
    assert caught.value.problems == (f"{path}:1:15: the file is not UTF-8 text (byte 0xFC "
                                     "cannot be read): save it as plain UTF-8 text",)


@pytest.mark.parametrize("load, error", [(load_options, OptionsError),
                                         (load_profile, CalibrationError)])
def test_options_and_profiles_in_latin1_are_refused_at_their_place(tmp_path, load, error):
    path = tmp_path / "class.toml"
    path.write_bytes("# für die Klasse\n".encode("latin-1"))
    with pytest.raises(error, match=r"class\.toml:1:4: the file is not UTF-8 text "
                                    r"\(byte 0xFC cannot be read\)"):
        load(path)


def test_named_values_in_latin1_are_refused_at_their_place(tmp_path):
    path = tmp_path / "names.toml"
    path.write_bytes("[names.ir]\nnah = 20  # für\n".encode("latin-1"))
    with pytest.raises(NamesFileError) as caught:
        load_names(path)
    assert [(d.line, d.col, d.code) for d in caught.value.diagnostics] == [(2, 14, "not-utf8")]


def test_a_run_log_a_spreadsheet_saved_again_replays_and_a_latin1_one_names_its_place(
        tmp_path):
    header = ("tick,time,raw0,raw1,raw2,raw3,raw4,raw5,raw6,raw7,ir0,ir1,ir2,ir3,ir4,ir5,ir6,"
              "ir7,amb0,amb1,amb2,amb3,amb4,amb5,amb6,amb7,x,y,heading,true_x,true_y,"
              "true_heading,v,phi,left,right,level,fired,visited")
    row = "0,0.1," + "0," * 8 + "inf," * 8 + "500," * 8 + "0,0,0,0,0,0,40,0,5,5,avoid,1,0|1"
    path = tmp_path / "run.csv"
    path.write_bytes(BOM + f"{header}\r\n{row}\r\n".encode())
    records, columns = read_records(path)
    assert columns[0] == "tick" and len(records) == 1 and records[0].level == "avoid"
    path.write_bytes(f"{header}\n{row}\n".replace(",avoid,", ",\xe4void,").encode("latin-1"))
    with pytest.raises(ReplayError, match=r"run\.csv:2:\d+: the file is not UTF-8 text "
                                          r"\(byte 0xE4 cannot be read\)"):
        read_records(path)


def test_a_file_windows_powershell_wrote_with_its_utf16_bom_reads_as_its_text(tmp_path):
    # `exmor check --format a.rules > b.rules` in Windows PowerShell 5 writes UTF-16 LE
    text = "// level: goal\r\n0: alpha>pos_small; v=0, phi=r_fast; v=fast, phi=0\r\n"
    for encoding in ("utf-16", "utf-16-be"):
        path = tmp_path / f"{encoding}.rules"
        data = text.encode(encoding)
        path.write_bytes(data if encoding == "utf-16" else b"\xfe\xff" + data)
        read, problems = read_controller_text(path)
        assert (read, problems) == (text, [])
    with pytest.raises(NotUtf8Error) as caught:
        decode_text("ab\ncd".encode("utf-16") + b"\x00")  # a byte short of a character
    assert (caught.value.line, caught.value.column) == (2, 3)
    assert "not UTF-16 text" in caught.value.reason


def test_a_world_or_options_file_saved_with_an_added_txt_says_where_it_is(tmp_path):
    (tmp_path / "room.toml.txt").write_text(WORLD, encoding="utf-8")
    (tmp_path / "class.toml.txt").write_text("[motor]\nspeed_limit = 10\n", encoding="utf-8")
    with pytest.raises(WorldError) as caught:
        load_world(tmp_path / "room.toml")
    assert caught.value.problems == (
        f"{tmp_path / 'room.toml'}: cannot read: No such file or directory; there is "
        "room.toml.txt: an editor added .txt, rename it room.toml",)
    with pytest.raises(OptionsError, match=r"there is class\.toml\.txt: an editor added "
                                           r"\.txt, rename it class\.toml\)$"):
        load_options(tmp_path / "class.toml")
    with pytest.raises(OptionsError) as caught:  # no such twin: the plain reason
        load_options(tmp_path / "other.toml")
    assert caught.value.problems[0].endswith("(No such file or directory)")


def test_a_device_or_a_link_to_nothing_is_refused_by_what_it_is(tmp_path):
    # reading /dev/zero never ends: `--world /dev/zero` filled 7 GB of memory in 20 s
    zero = tmp_path / "room.toml"
    zero.symlink_to("/dev/zero")
    with pytest.raises(WorldError) as caught:
        load_world(zero)
    assert caught.value.problems == (f"{zero}: cannot read: it is a device, not a file",)
    (tmp_path / "gone.fcl").symlink_to(tmp_path / "nowhere.fcl")
    with pytest.raises(OptionsError) as caught:
        load_options(tmp_path / "gone.fcl")
    assert caught.value.problems[0].endswith(
        f"(it is a link to {tmp_path / 'nowhere.fcl'}, which is not there)")


def test_rules_written_in_a_word_processor_are_named_as_such(tmp_path):
    path = tmp_path / "goal.rules"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as document:  # what a .docx is
        document.writestr("word/document.xml", "<w:t>0: ir0&lt;far; v=0, phi=90</w:t>" * 40)
    _, problems = read_controller_text(path)
    assert problems[0].code == "not-utf8"
    assert problems[0].hint == ("it is a zip archive, as a Word or LibreOffice document is: "
                                "copy its text into a plain-text editor and save it as UTF-8")
    path.write_bytes(b"%PDF-1.7\n\xe2\xe3\xcf\xd3\n")
    assert read_controller_text(path)[1][0].hint.startswith("it is a PDF document")


@given(st.text().filter(lambda s: not s.startswith("\ufeff")
                        and s.replace("\r\n", "").count("\r") == 0),  # no lone CR
       st.sampled_from(["utf-8", "utf-8-sig", "utf-16", "utf-16-be-bom"]))
def test_any_text_saved_by_any_of_these_editors_reads_back_as_itself(text, saved_as):
    data = (b"\xfe\xff" + text.encode("utf-16-be", "surrogatepass")
            if saved_as == "utf-16-be-bom" else text.encode(saved_as, "surrogatepass"))
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:  # a lone surrogate is no text any editor saves
        return
    assert decode_text(data) == text


@given(st.binary(max_size=200))
def test_any_bytes_are_text_or_a_placed_refusal(data):
    try:
        decode_text(data)
    except NotUtf8Error as exc:
        assert exc.line >= 1 and exc.column >= 1 and 0 <= exc.byte <= 255
        assert exc.message("f").startswith(f"f:{exc.line}:{exc.column}: the file is not ")


def test_a_lone_cr_ends_a_line_as_the_classic_mac_wrote_them(tmp_path):
    # read as one line, the rule file was a comment alone: "the file contains no rules"
    path = tmp_path / "goal.rules"
    path.write_bytes(b"// level: goal\r0: alpha>pos_small; v=0, phi=r_fast; #1\r"
                     b"1: alpha<neg_small; v=0, phi=l_fast; v=fast, phi=0\r")
    text, problems = read_controller_text(path)
    assert problems == [] and text.splitlines()[1].startswith("0: alpha")
    assert decode_text(b"a\r\nb\rc") == "a\r\nb\nc"  # CR LF is left as it is
    with pytest.raises(NotUtf8Error) as caught:
        decode_text(b"a\rb\r\xfc")
    assert (caught.value.line, caught.value.column) == (3, 1)
