# Evaluator settings (libs/metrics, `pls4d eval`, the metrics sink). The values equal the
# reference evaluators', so that numbers compare with published tables.
lstq:
  # A ground-truth segment of one frame joins its tube only with MORE than this many points
  # (Panoptic4DEval --min_inst_points). With 50, ground truth scores S_assoc < 1 against itself.
  min_inst_points: 50
panoptic:
  # Single-scan PQ: unmatched segments count as FP / FN from this many points (evaluate_panoptic).
  min_points: 50
mots:
  # MOTSA / PTQ: ground-truth thing and predicted segments need at least this many points.
  min_points: 50
  # Predicted instance ids from this value on are thing segments (the 4D-PLS output offset).
  min_pred_instance_id: 20
