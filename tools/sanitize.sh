#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (preset
# "asan": g++, -O2 -g, -fsanitize=address,undefined, UBSan errors fatal; tests/ and the
# crumble binary they run are both instrumented). Leak checks are on; the suppressions
# in tools/sanitizer/lsan.supp cover Open MPI's own allocations only.
# Left out by default, because each replays whole staged runs (tens of thousands of steps)
# whose code the shorter cases run under ASan too, and together they took most of CI's
# 5,400 s: slow_under_asan below, each with its ASan time (docs/reliability.md says which
# cases cover their code). CRUMBLE_ASAN_EXCLUDE (a ctest -E regex)
# replaces the list; CRUMBLE_ASAN_EXCLUDE="" runs everything.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${CRUMBLE_JOBS:-$(nproc)}"
cmake --preset asan >/dev/null
cmake --build build/asan -j"$jobs"
args=(--preset asan -j"$jobs")
slow_under_asan=(  # seconds under ASan, Xeon Skylake-SP host, 2 jobs
  'Compress\.SettleShrinksTheCrystalToOverlapD0UnderPe'        # 600,000 steps
  'Compress\.SettleContinuesExactlyFromACheckpointInsideIt'    # 265
  'Compress\.ContinuesExactlyFromAMidStageCheckpoint'          # 61
  'Compress\.IsotropicBringsBothPressuresToPe'                 # 122
  'Compress\.AffineReachesPePressureAndRest'                   # 117
  'Compress\.MotionCriterionSeesRestThroughChatter'            # 72
  'Compress\.IsotropicClosesAHexagonalGridIntoACrystal'        # 61
  'Experiment\.LookAheadGivesTheSameRunAsWithout'              # 271
  'Experiment\.KilledAndResumedEqualsUninterrupted'            # 231
  'Experiment\.FractureSaturationEndIsTheFirstSaturatedProgressRow'  # 145
  'Experiment\.RampedRelaxationContinuesExactlyFromAMidStageCheckpoint'  # 107
  'Experiment\.SplitDriveMovesBothLayersAtHalfTheRelativeSpeed'  # 105
  'Experiment\.SaturationCountsSurviveAStopAndResume'          # 99
  'Experiment\.FractureEndStrainRunsOnAndRecordsTheDrop'       # 83
  'MovieCommand\.BrokenContactsOfAFracturedSample'             # 169
  'SweepStop\.'                                                # 215, 253
  'Sweep\.FinishedRunsAreKeptAndBadKeysRefused'                # 51
  'Sweep\.FromAnotherSweepsCheckpoints'                        # 78
  'Sweep\.SerialAndTwoMpiRanksGiveTheSameTable'                # 75
  'AnalyzeCommand\.CrackReferenceOfAnotherStageEqualsTheRunWithIt'  # 87
  'AnalyzeCommand\.RecomputesWithOtherThresholds'              # 46
  'AnalyzeCommand\.PackingMeasuresReadTheRelaxationsEnd'       # 43
  '^CaseMessages$'                                              # 326: messages (fuzz_config reads cases)
  '^InstallPrefix$' '^DebPackage$'                              # 98, 40: packaging
  '^LammpsPacking\.'                                           # 24 x 24 packings against the reference kernel
)
exclude="${CRUMBLE_ASAN_EXCLUDE-$(IFS='|'; echo "${slow_under_asan[*]}")}"
[ -n "$exclude" ] && args+=(-E "$exclude")
ctest "${args[@]}"
