"""UI test fixtures: dialogs answer without a person, and QSettings live in a temporary folder."""

import pytest
from PySide6 import QtCore, QtWidgets


@pytest.fixture(autouse=True)
def dialogs(monkeypatch, tmp_path):
    """Modal message boxes would wait for a click: record them and answer Discard / Yes."""
    QtCore.QSettings.setDefaultFormat(QtCore.QSettings.Format.IniFormat)
    QtCore.QSettings.setPath(QtCore.QSettings.Format.IniFormat, QtCore.QSettings.Scope.UserScope, str(tmp_path))
    QtCore.QCoreApplication.setOrganizationName("voxedit-tests")
    QtCore.QCoreApplication.setApplicationName("voxedit-tests")
    QtCore.QStandardPaths.setTestModeEnabled(True)
    shown = []
    buttons = QtWidgets.QMessageBox.StandardButton

    def question(parent, title, text, *args, **kwargs):
        shown.append(("question", title, text))
        return buttons.Discard if "Unsaved" in title else buttons.No

    def critical(parent, title, text, *args, **kwargs):
        shown.append(("critical", title, text))
        return buttons.Ok

    monkeypatch.setattr(QtWidgets.QMessageBox, "question", question)
    monkeypatch.setattr(QtWidgets.QMessageBox, "critical", critical)
    return shown
