"""The gap workflow: where a model and a measured log disagree, which effect is
missing, and the model repaired (`drakeloop gap`)."""
