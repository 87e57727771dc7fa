# correspondence.yaml with 256 random source pixels per pair supervised besides the keypoints
# (loss.correspondence_points).
#   vtrbench train scenarios/studies/learned_hdr_recipe/dense_correspondence.yaml \
#     --data data/train --out dense
base: correspondence.yaml
time_limit_min: 75
loss:
  correspondence_points: 256
