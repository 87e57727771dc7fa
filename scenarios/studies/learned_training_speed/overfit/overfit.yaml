# dense_correspondence.yaml memorising 12 day-against-day training pairs (../overfit_pairs.csv, as
# both pairs_train.csv and pairs_validation.csv of a dataset folder with the training dataset's
# frames): 4 steps an epoch.
base: ../../learned_hdr_recipe/dense_correspondence.yaml
pairs_per_epoch: 12
validation_pairs: 12
max_epochs: 80
time_limit_min: 12
threads: 1
