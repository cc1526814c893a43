"""The option dialog: named values and every setting of the options file, by table.

The fields are built from the options' own metadata (`SETTINGS`: kind, unit, range,
help), so a setting added to the core appears here without a change, and each value is
checked on entry by the setting's own `problem()`, the check the file loader uses: an
out-of-range value is marked at once with the allowed range, and OK and Apply stay
disabled until every field is right. OK and Apply save the options file (atomically) and
apply what the core allows live; the rest takes effect at the next reset.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from PySide6.QtWidgets import (QCheckBox, QComboBox, QDialog, QDialogButtonBox, QFileDialog,
                               QFormLayout, QHBoxLayout, QLabel, QLineEdit, QPushButton,
                               QTabWidget, QVBoxLayout, QWidget)

from exmor.calibration import BUILTIN_LIGHTS
from exmor.body import Body
from exmor.khepera.profiles import PROFILES, RobotProfile
from exmor.session.options import (AUTO_PROFILE, SECTIONS, Options, OptionsError,
                                   SensorOptions, Setting, forward_speed_problem,
                                   resolve_profile)
from exmor.gui.host import SessionHost
from exmor.gui.names_table import NamesEditor, decimal_comma_hint

CHOICE_TEXTS = {"robot.model": lambda name: f"{PROFILES[name].title} ({name})"}
"""How a choice is shown where its value alone says little (the value is what is saved)."""

MODEL_FIGURES = {"robot.wheel_base": lambda body: body.wheel_base,
                 "robot.body_radius": lambda body: body.radius}
"""Settings where 0 means the chosen model's figure: the dialog shows that figure."""

PROFILE_WORDS = (AUTO_PROFILE, *BUILTIN_LIGHTS)
"""The calibration profiles named, not files: the choices the profile field lists."""

TAB_TITLES = {"motor": "Motor", "goal": "Goal", "robot": "Robot", "link": "Link",
              "loop": "Control loop", "sensors": "Calibration", "map": "Map",
              "explore": "Exploration"}


def _parse(setting: Setting, text: str) -> Any:
    """The value a field's text stands for, as TOML would read it."""
    text = text.strip()
    if setting.kind == "sensors":  # "0, 1, 2" (or "0 1 2"): a list of sensor numbers
        parts = text.replace(",", " ").split()
        try:
            return [int(part) for part in parts]
        except ValueError:
            return text
    if setting.kind in ("int", "float", "speed"):
        try:
            return int(text)
        except ValueError:
            pass
        try:
            return float(text)
        except ValueError:
            return text
    return text


def _profile_problem(value: str, options_path: Path | None) -> str | None:
    """Why a calibration profile file cannot be used (read as a run would read it)."""
    try:
        resolve_profile(Options(sensors=SensorOptions(profile=value)), options_path)
    except (OSError, ValueError) as exc:
        return str(exc)
    return None


def _shown(value: Any) -> str:
    if isinstance(value, (list, tuple)):
        return ", ".join(str(v) for v in value)
    if isinstance(value, float) and value.is_integer():
        return f"{value:g}"
    return str(value)


def _figure_text(profile: RobotProfile, figure: Callable[[Body], float], *,
                 taken: bool) -> str:
    own = f"the {profile.title}'s own, {figure(profile.body):g} mm"
    return f"0: {own}" if taken else f"0 would be {own}"


class SettingField:
    """One setting: its editor, its unit and the problem with what was typed."""

    def __init__(self, table: str, setting: Setting, value: Any, dialog: OptionsDialog) -> None:
        self.table, self.setting, self.dialog = table, setting, dialog
        self.problem = QLabel()
        self.problem.setStyleSheet("color: #b00000;")
        self.problem.setWordWrap(True)
        self.problem.hide()
        if setting.kind == "bool":
            self.editor: QWidget = QCheckBox("on")
            self.editor.setChecked(bool(value))
            self.editor.toggled.connect(lambda _: dialog.revalidate())
        elif setting.kind == "choice":
            self.editor = QComboBox()
            shown = CHOICE_TEXTS.get(f"{table}.{setting.key}", str)
            for choice in setting.choices:
                self.editor.addItem(shown(choice), choice)
            self.editor.setCurrentIndex(max(self.editor.findData(value), 0))
            self.editor.currentIndexChanged.connect(lambda _: dialog.revalidate())
        elif setting.kind in ("speed", "profile"):
            self.editor = QComboBox()
            self.editor.setEditable(True)
            self.editor.setEditText(_shown(value))
            self.editor.editTextChanged.connect(lambda _: dialog.revalidate())
        else:
            self.editor = QLineEdit(_shown(value))
            self.editor.textEdited.connect(lambda _: dialog.revalidate())
        self.editor.setToolTip(f"{setting.help}; allowed: {setting.described()}")
        self.editor.setObjectName(f"{table}.{setting.key}")
        self.model_figure = QLabel()  # for MODEL_FIGURES: the model's figure that 0 takes

    def text(self) -> str:
        if isinstance(self.editor, QCheckBox):
            return "true" if self.editor.isChecked() else "false"
        if isinstance(self.editor, QLineEdit):
            return self.editor.text()
        if self.setting.kind == "choice":
            return str(self.editor.currentData())
        return self.editor.currentText()

    def set_text(self, text: str) -> None:
        """Type into the field, as a user would (a switch: "true" or "false")."""
        if isinstance(self.editor, QCheckBox):
            self.editor.setChecked(text.strip().lower() == "true")
        elif isinstance(self.editor, QLineEdit):
            self.editor.setText(text)
            self.dialog.revalidate()
        elif self.setting.kind == "choice":
            index = self.editor.findData(text)
            index = index if index >= 0 else self.editor.findText(text)
            if index >= 0:
                self.editor.setCurrentIndex(index)
        else:
            self.editor.setEditText(text)

    def value(self) -> Any:
        if isinstance(self.editor, QCheckBox):
            return self.editor.isChecked()
        if self.setting.kind == "choice":
            return self.editor.currentData()
        return _parse(self.setting, self.text())

    def check(self, names) -> str | None:
        value = self.value()
        reason = self.setting.problem(value)
        if reason is None and self.setting.kind == "speed":
            reason = forward_speed_problem(value, names)
        if reason is None and self.setting.kind == "profile" and value not in PROFILE_WORDS:
            reason = _profile_problem(value, self.dialog.host.options_path)
        if reason is not None and isinstance(self.editor, QLineEdit):
            reason += decimal_comma_hint(self.text())
        message = None if reason is None else f"{self.table}.{self.setting.key}: {reason}"
        self.problem.setText(message or "")
        self.problem.setVisible(message is not None)
        self.editor.setStyleSheet("background: #ffd0d0;" if message else "")
        return message


class OptionsDialog(QDialog):
    """Edits a copy of the host's options; OK/Apply hand the result to the host."""

    def __init__(self, host: SessionHost, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.host = host
        self.setWindowTitle("Options")
        self.resize(760, 540)
        options = host.options
        self.tabs = QTabWidget()
        self.names = NamesEditor(options.names)
        self.names.changed.connect(self.revalidate)
        self.tabs.addTab(self.names, "Named values")
        self.fields: dict[str, SettingField] = {}
        for table, cls in SECTIONS.items():
            self.tabs.addTab(self._section_tab(table, cls, getattr(options, table)),
                             TAB_TITLES.get(table, table))
        self.problems = QLabel()
        self.problems.setStyleSheet("color: #b00000;")
        self.problems.setWordWrap(True)
        where = host.options_path
        self.file_label = QLabel(f"saved to {where}" if where else "not saved (no options file)")
        self.file_label.setStyleSheet("color: #606060;")
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                        | QDialogButtonBox.StandardButton.Apply
                                        | QDialogButtonBox.StandardButton.Cancel)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        self.apply_button.clicked.connect(self.apply)
        layout = QVBoxLayout(self)
        layout.addWidget(self.tabs, 1)
        layout.addWidget(self.problems)
        layout.addWidget(self.file_label)
        layout.addWidget(self.buttons)
        self._fill_speed_names()
        self.revalidate()

    @property
    def ok_button(self) -> QPushButton:
        return self.buttons.button(QDialogButtonBox.StandardButton.Ok)

    @property
    def apply_button(self) -> QPushButton:
        return self.buttons.button(QDialogButtonBox.StandardButton.Apply)

    def _section_tab(self, table: str, cls: type, section: Any) -> QWidget:
        page = QWidget()
        form = QFormLayout(page)
        for setting in cls.SETTINGS:
            field = SettingField(table, setting, getattr(section, setting.key), self)
            self.fields[f"{table}.{setting.key}"] = field
            row = QHBoxLayout()
            row.addWidget(field.editor, 1)
            unit = QLabel(setting.unit or "")
            unit.setMinimumWidth(110)
            row.addWidget(unit)
            if f"{table}.{setting.key}" in MODEL_FIGURES:
                widest = max(field.model_figure.fontMetrics().horizontalAdvance(
                    _figure_text(p, figure, taken=False)) for p in PROFILES.values()
                    for figure in MODEL_FIGURES.values())
                field.model_figure.setMinimumWidth(widest + 8)  # the fields stay aligned
                row.addWidget(field.model_figure)
            if setting.kind == "profile":
                field.editor.addItems(list(PROFILE_WORDS))
                field.editor.setEditText(_shown(getattr(section, setting.key)))
                browse = QPushButton("File…")
                browse.clicked.connect(lambda _=False, f=field: self._browse_profile(f))
                row.addWidget(browse)
            help_text = QLabel(f"{setting.help}; allowed: {setting.described()}")
            help_text.setStyleSheet("color: #606060;")
            help_text.setWordWrap(True)
            form.addRow(setting.key.replace("_", " "), row)
            form.addRow("", help_text)
            form.addRow("", field.problem)
        return page

    def _fill_speed_names(self) -> None:
        field = self.fields["motor.forward_speed"]
        text = field.text()
        try:
            names = self.names.names()
        except ValueError:
            return
        field.editor.blockSignals(True)
        field.editor.clear()
        field.editor.addItems(list(names.names("v")))
        field.editor.setEditText(text)
        field.editor.blockSignals(False)

    def _browse_profile(self, field: SettingField) -> None:
        start = str(self.host.options_path.parent if self.host.options_path else Path.home())
        name, _ = QFileDialog.getOpenFileName(self, "Calibration profile", start,
                                              "Profiles (*.toml);;All files (*)")
        if name:
            field.set_text(name)

    def field(self, path: str) -> SettingField:
        """The field of a setting, by its dotted key (`motor.speed_limit`)."""
        return self.fields[path]

    def revalidate(self) -> list[str]:
        """Check every field; OK and Apply only while all are right. Returns the problems."""
        if not hasattr(self, "buttons"):
            return []  # still being built
        self._show_model_figures()
        problems = list(self.names.problems())
        try:
            names = self.names.names()
        except ValueError:
            names = self.host.options.names
        for field in self.fields.values():
            message = field.check(names)
            if message:
                problems.append(message)
        self.problems.setText("" if not problems else
                              f"{len(problems)} problem{'s' * (len(problems) != 1)}: "
                              "fix them to save")
        self.ok_button.setEnabled(not problems)
        self.apply_button.setEnabled(not problems)
        return problems

    def _show_model_figures(self) -> None:
        """Beside each setting where 0 means the model's: that figure, for the model chosen
        now, and whether 0 takes it."""
        profile = PROFILES[self.fields["robot.model"].value()]
        for key, figure in MODEL_FIGURES.items():
            field = self.fields[key]
            taken = field.value() == 0
            field.model_figure.setText(_figure_text(profile, figure, taken=taken))
            field.model_figure.setToolTip("0 takes the robot model's own figure"
                                          + (" (as now)" if taken else ""))

    def options(self) -> Options:
        """The options the dialog shows; OptionsError (or ValueError) while one is wrong."""
        names = self.names.names()
        sections = {}
        for table, cls in SECTIONS.items():
            values = {s.key: self.fields[f"{table}.{s.key}"].value() for s in cls.SETTINGS}
            sections[table] = cls(**values)
        return Options(names=names, **sections)

    def apply(self) -> bool:
        """Save and apply; False (and the reason shown) when something is wrong."""
        if self.revalidate():
            return False
        try:
            options = self.options()
        except (OptionsError, ValueError) as exc:
            self.problems.setText(str(exc))
            return False
        problems = self.host.apply_options(options)
        self.problems.setText("\n".join(problems))
        self._fill_speed_names()
        return not problems

    def accept(self) -> None:
        if self.apply():
            super().accept()
