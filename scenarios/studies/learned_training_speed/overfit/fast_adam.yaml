# overfit.yaml with Adam's learning rate at 2e-3 instead of 5e-4, 40 epochs.
base: overfit.yaml
max_epochs: 40
learning_rate: 2.0e-3
