"""What a result folder holds and shows: result files and Markdown tables (:mod:`.outputs`), figures
(:mod:`.plots`, matplotlib) and report.html (:mod:`.html_report`)."""
