# dense_correspondence.yaml with Adam's learning rate at 2e-3 instead of 5e-4.
#   vtrbench train scenarios/studies/learned_training_speed/fast_adam.yaml --data data/train --out ARM
base: ../learned_hdr_recipe/dense_correspondence.yaml
time_limit_min: 60
learning_rate: 2.0e-3
