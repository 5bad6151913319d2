# a khepmj study (docs/STUDY.md): `python scripts/study.py --out <this folder>` resumes it,
# --methods/--seeds grow it, --report <this folder> rewrites its report
methods:
- 1
- 2
- 3
- 5
- 6
- 7
- 8
seeds:
- 0
- 1
- 2
- 3
- 4
- 5
- 6
- 7
- 8
- 9
arena: arena/ks-lamp.xml
preset: null
generations: null
set:
  coevolution.fixed_start:
  - 170
  - 220
  - 0
test_trials: 10
test_seed: 0
