#!/usr/bin/env bash
# The out-of-distribution protocol behind the README's headline figures, end to end:
#   1. a training cohort of randomized phantoms (seeds 10000 + 100 i + k, NRRD) and a disjoint test cohort
#      (seeds 20000 + 100 i + k, written as DICOM series), every stratum of the family;
#   2. polyp-cad study on the test cohort with --train-cohort --leave-one-stratum-out: each test stratum is
#      scored by a model trained on the other strata of the training cohort only; FROC per stratum, the worst
#      stratum, and the paper's two-feature rule beside it;
#   3. --train-model writes the model trained on the whole training cohort, with operating points calibrated on
#      its cross-validated FROC and the seeds, strata and generator version it was trained on.
# The feature set (FEATURES) and the model (boosted trees of depth 5, 400 rounds; MODEL_OPTIONS) were chosen by
# leave-one-stratum-out cross-validation on the training cohort alone (README, "How well it detects: scans the model
# never saw").
# With the defaults (40 training and 10 test scans a stratum) this is the cohort the shipped model was trained and
# tested on: 560 training scans (two of them, narrow-lumen 11112 and 11126, have no lumen the CAD accepts: move them
# out of WORKDIR/train, or the study runs detect on them again and reports them) and 140 test scans.
# FIRST_EXTRA_TRAIN and FIRST_EXTRA_TEST add scans to the first four strata of the list (standard, low-dose,
# thick-slices, thin-slices); the cohort of the model shipped before this one was 6 + 2 and 4 + 1 a stratum.
# usage: out-of-distribution.sh POLYP_CAD WORKDIR [TRAIN_PER_STRATUM [TEST_PER_STRATUM]]
set -euo pipefail
cad=${1:?usage: out-of-distribution.sh POLYP_CAD WORKDIR [TRAIN_PER_STRATUM [TEST_PER_STRATUM]]}
work=${2:?usage: out-of-distribution.sh POLYP_CAD WORKDIR [TRAIN_PER_STRATUM [TEST_PER_STRATUM]]}
train_n=${3:-40}
test_n=${4:-10}
features=${FEATURES:-winding_angle,mean_radius_mm,hyperbolic_percentage,closed,extent_mm,mean_cv,interior_contrast_hu,interior_texture,protrusion_mm,mean_si,line_mean_k1,line_mean_k2,ring_fold_mm,interior_air_fraction,selected_loops,loop_gap_mm,selected_streamlines,streamlines,volume_mm3}
mkdir -p "$work"
i=0
extra_train=${FIRST_EXTRA_TRAIN:-0}
extra_test=${FIRST_EXTRA_TEST:-0}
for s in $("$cad" phantom --list-strata | awk '$1 != "any" { print $1 }'); do
  n_train=$train_n
  n_test=$test_n
  if ((i < 4)); then
    n_train=$((train_n + extra_train))
    n_test=$((test_n + extra_test))
  fi
  for ((k = 0; k < n_train; ++k)); do
    d=$work/train/$s-$((10000 + 100 * i + k))
    [ -f "$d/truth.json" ] || "$cad" phantom --randomize --stratum "$s" --seed $((10000 + 100 * i + k)) \
      --format nrrd --out "$d" > /dev/null
  done
  for ((k = 0; k < n_test; ++k)); do
    d=$work/test/$s-$((20000 + 100 * i + k))
    [ -f "$d/truth.json" ] || "$cad" phantom --randomize --stratum "$s" --seed $((20000 + 100 * i + k)) \
      --format dicom --out "$d" > /dev/null
  done
  i=$((i + 1))
done
read -r -a model_options <<< "${MODEL_OPTIONS:---model-kind trees --tree-depth 5 --boost-rounds 400}"
"$cad" study --cohort "$work/test" --train-cohort "$work/train" --leave-one-stratum-out --features "$features" \
  "${model_options[@]}" \
  --train-model "$work/model.json" --out "$work/study" --render none
echo "held-out figures: $work/study/table.txt and study.json; the model trained on every stratum: $work/model.json"
