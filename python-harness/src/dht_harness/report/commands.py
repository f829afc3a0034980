"""The command report: report.html of an existing result folder."""

from __future__ import annotations

import os

from . import html_report


def cmd_report(args) -> int:

    path = html_report.write(args.folder, args.output)
    size = os.path.getsize(path)
    print(f"report: {os.path.abspath(path)} ({size / 1e6:.1f} MB, {html_report.folder_kind(args.folder)})")
    return 0
