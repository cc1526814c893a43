"""Named values: defaults, editing, and the options file that changes them."""

from __future__ import annotations

import copy
import pickle

import pytest

from exmor.language import (DEFAULT_NAMES, NamedValues, NamesFileError, dump_names, load_names,
                            parse_names, save_names)

PAPER_WORDS = {"far": "ir", "near": "rho", "pos_small": "angle", "neg_small": "angle",
               "slow": "v", "fast": "v", "l_slow": "phi", "r_slow": "phi", "l_fast": "phi",
               "r_fast": "phi"}


@pytest.mark.parametrize(("word", "category"), PAPER_WORDS.items())
def test_the_papers_words_exist_by_default(word, category):
    assert DEFAULT_NAMES.get(category, word) is not None


def test_the_papers_example_close_is_50_mm():
    assert DEFAULT_NAMES.value("ir", "close") == 50


def test_right_turns_are_positive_and_left_turns_negative():
    t = DEFAULT_NAMES.table("phi")
    assert t["r_slow"] > 0 and t["r_fast"] > t["r_slow"]
    assert t["l_slow"] < 0 and t["l_fast"] < t["l_slow"]


def test_a_word_may_mean_different_numbers_in_different_categories():
    assert DEFAULT_NAMES.value("ir", "near") == 30
    assert DEFAULT_NAMES.value("rho", "near") == 100
    assert DEFAULT_NAMES.categories_of("near") == ("ir", "rho")


def test_editing_returns_a_new_set_and_leaves_the_old_one_alone():
    edited = DEFAULT_NAMES.with_value("ir", "close", 45).with_value("ir", "very_close", 20)
    assert edited.value("ir", "close") == 45 and edited.value("ir", "very_close") == 20
    assert DEFAULT_NAMES.value("ir", "close") == 50
    assert DEFAULT_NAMES.get("ir", "very_close") is None
    assert edited.without("ir", "very_close") == DEFAULT_NAMES.with_value("ir", "close", 45)


def test_named_values_cannot_be_changed_in_place():
    with pytest.raises(TypeError):
        DEFAULT_NAMES.table("ir")["close"] = 1  # type: ignore[index]
    with pytest.raises(AttributeError):
        DEFAULT_NAMES.extra = 1  # type: ignore[attr-defined]


def test_copies_are_equal_and_survive_pickling():
    assert copy.copy(DEFAULT_NAMES) == DEFAULT_NAMES
    assert copy.deepcopy(DEFAULT_NAMES) == DEFAULT_NAMES
    assert pickle.loads(pickle.dumps(DEFAULT_NAMES)) == DEFAULT_NAMES
    assert hash(NamedValues(DEFAULT_NAMES.as_dict())) == hash(DEFAULT_NAMES)


@pytest.mark.parametrize(("category", "name", "value", "message"), [
    ("speed", "x", 1, "there is no category 'speed'"),
    ("v", "2fast", 1, "`2fast` cannot be a name"),
    ("v", "phi", 1, "`phi` is a variable"),
    ("v", "x", True, "must be a number"),
    ("v", "x", float("nan"), "finite"),
    ("ir", "x", -1, "sensor distances cannot be below 0 mm"),
    ("raw", "x", 2000, "raw proximity values cannot be above 1023"),
])
def test_bad_edits_are_refused_with_a_reason(category, name, value, message):
    with pytest.raises(ValueError, match=message):
        DEFAULT_NAMES.with_value(category, name, value)


def test_an_options_file_changes_only_what_it_lists(tmp_path):
    path = tmp_path / "options.toml"
    path.write_text("[names.ir]\nclose = 45\nhug = 20\n\n[names.v]\nfast = 120.5\n"
                    "[other]\nignored = true\n", encoding="utf-8")
    names = load_names(path)
    assert names.value("ir", "close") == 45 and names.value("ir", "hug") == 20
    assert names.value("v", "fast") == 120.5
    assert names.value("ir", "far") == DEFAULT_NAMES.value("ir", "far")


def test_dotted_and_inline_forms_are_read_too():
    names = parse_names('[names]\nir.close = 44\nphi = { r_fast = 80 }\n')
    assert names.value("ir", "close") == 44 and names.value("phi", "r_fast") == 80


def test_dumped_names_load_back_equal(tmp_path):
    edited = DEFAULT_NAMES.with_value("angle", "tiny", 0.25).with_value("ir", "far", 58)
    path = tmp_path / "names.toml"
    save_names(path, edited)
    assert load_names(path, base=NamedValues()) == edited
    assert "[names.ir]  # sensor distances, mm" in dump_names(edited)
    assert [p.name for p in tmp_path.iterdir()] == ["names.toml"]  # no temporary left over


def test_a_missing_options_file_is_a_diagnostic(tmp_path):
    with pytest.raises(NamesFileError) as caught:
        load_names(tmp_path / "nope.toml")
    (d,) = caught.value.diagnostics
    assert d.render().startswith(f"{tmp_path / 'nope.toml'}: error: cannot read the file")


def test_all_problems_of_an_options_file_come_at_once():
    with pytest.raises(NamesFileError) as caught:
        parse_names("[names.ir]\nclose = 'x'\nfar = -1\n", "o.toml")
    assert [str(d) for d in caught.value.diagnostics] == [
        "o.toml:2:9: error: names.ir.close: the value must be a number (in mm)",
        "o.toml:3:7: error: names.ir.far: sensor distances cannot be below 0 mm",
    ]
    assert str(caught.value).count("\n") == 1
