# Metric gates of configs/smoke.yaml: `comand run configs/smoke.yaml` fails,
# naming the metric, the gate and the value, when one does not hold
# (stages/report/gates.h). Floors and ceilings leave room for the run-to-run
# spread across machines and thread counts; tighten them as the models
# improve. Chance levels depend on the pool (evaluate/metrics.json
# protocol.pool): top-3 chance = 3 / pool.
#
# Measured on 2026-12-12 (2 cores): Real R@3 0.887 at pool 19 (chance
# 0.158), Real FID 0.0145, evaluator validation loss 12.4 (50.3 untrained).
- name: real_r_precision_top3
  metric: evaluate/real/r_precision/2
  min: 0.6
- name: real_fid
  metric: evaluate/real/fid
  max: 0.1
- name: evaluator_val_loss
  metric: evaluator/val_loss
  max: 20.0
# Generated rows (measured 2026-12-12: COMAND R@3 0.654, FID 18.8; after
# matching R@3 0.630, FID 17.6, MultiModality 0.75).
- name: comand_r_precision_top3
  metric: evaluate/comand/r_precision/2
  min: 0.4
- name: comand_fid
  metric: evaluate/comand/fid
  max: 40.0
- name: comand_matched_r_precision_top3
  metric: evaluate/comand_matched/r_precision/2
  min: 0.4
- name: comand_matched_fid
  metric: evaluate/comand_matched/fid
  max: 40.0
# Multi-action scoring (evaluate/multiaction.json): the classifier must read
# real motion, and composed 2-action sequences must stay well above chance
# (1/12 labels); the cross-fade baseline of real clips is near 1.
- name: action_classifier_heldout_accuracy
  metric: evaluate/classifier/heldout_accuracy
  file: multiaction.json
  min: 0.8
- name: multiaction_2_comand_segment_accuracy
  metric: evaluate/settings/0/comand/segment_accuracy
  file: multiaction.json
  min: 0.2
- name: multiaction_2_crossfade_segment_accuracy
  metric: evaluate/settings/0/crossfade/segment_accuracy
  file: multiaction.json
  min: 0.8
