"""What the paper reports, for reports to set beside our numbers: Table 1 (methods 1-2) and
Table 2 (methods 3-5), mean and best success % over 10 runs; Table 3 (6-8) is not in our copy."""

PAPER = {1: (36.3, 52), 2: (64.9, 79), 3: (56.4, 64), 4: (67.3, 84), 5: (68.5, 87)}
NAMES = {1: "GA, fixed start", 2: "GA, random start", 3: "standard co-evolution", 4: "3 + sharing",
         5: "4 + inter-generation fitness", 6: "modified co-evolution", 7: "6 + sharing",
         8: "7 + inter-generation fitness",
         # beyond the paper (docs/MODEL.md "Methods 9 and 10"); PAPER has no numbers for them
         9: "8, competitive sharing + hall of fame", 10: "5, competitive sharing + hall of fame",
         # beyond the paper (docs/MODEL.md "The robots' optimiser"): the robots bred by CMA-ES
         11: "8 with CMA-ES robots", 12: "2 with CMA-ES robots"}
