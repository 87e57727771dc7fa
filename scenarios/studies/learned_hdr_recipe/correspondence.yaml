# paper_losses.yaml with the correspondence loss (weight 1) on the source keypoints.
#   vtrbench train scenarios/studies/learned_hdr_recipe/correspondence.yaml --data data/train \
#     --out correspondence
base: paper_losses.yaml
loss:
  correspondence_weight: 1.0
