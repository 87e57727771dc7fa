base: dense_correspondence.yaml
validation_pairs: 600
threads: 2
