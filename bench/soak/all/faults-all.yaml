name: faults-all
worlds:
  - {source: 'random:1,2,3,4', seeds: '1-50'}
strategies: [nbv]
mappers: [slam]
time: 15
config: {faults: {preset: all, first_s: 1, all_gap_s: 1.5}}
