# Method 9 (beyond the paper): modified co-evolution + competitive fitness sharing + a hall of
# fame + inter-generation fitness (docs/MODEL.md "Methods 9 and 10"). 660 + 300 evaluations
# per generation at the paper's sizes once the archive holds 3.
base: base.yaml
method: 9
coevolution:
  scheme: modified
  sharing: true
  pattern_sharing: competitive
  inter_generation: true
  archive_size: 20
  archive_sample: 3
