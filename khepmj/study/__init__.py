"""Studies: a grid of methods x seeds on one arena (grid), its folder, report, figures, progress
and statistics, and the numbers the paper reports."""
