#pragma once
// The learned-feature network and its differentiable blocks, in LibTorch. This header includes
// torch/torch.h: include it only from the learned-feature sources and their tests, never from a
// public header.

#include <torch/torch.h>

#include <vector>

namespace vtrb::localization::learned {

/// Pixels per keypoint window side: one keypoint per 16x16 window.
inline constexpr int kWindow = 16;

/// Two 3x3 convolutions (padding 1), each followed by batch normalisation and a ReLU.
class DoubleConvImpl : public torch::nn::Module {
 public:
  DoubleConvImpl(int in_channels, int out_channels);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  torch::nn::Sequential layers_;
};
TORCH_MODULE(DoubleConv);

/// One decoder of the U-Net: four steps of bilinear x2 upsampling (corners aligned), concatenation
/// with the encoder's skip map and a DoubleConv (widths 8m, 4m, 2m, m), then a 1x1 convolution to
/// one channel.
class DecoderImpl : public torch::nn::Module {
 public:
  explicit DecoderImpl(int width);
  /// `encoder`: the five encoder maps, finest first. Returns [B, 1, H, W] logits.
  torch::Tensor forward(const std::vector<torch::Tensor>& encoder);

 private:
  torch::nn::ModuleList steps_;
  torch::nn::Conv2d head_{nullptr};
};
TORCH_MODULE(Decoder);

/// The network's dense outputs for a batch of images.
struct NetworkOutput {
  torch::Tensor keypoint_logits;       ///< [B, 1, H, W]
  torch::Tensor scores;                ///< [B, 1, H, W], in (0, 1)
  std::vector<torch::Tensor> encoder;  ///< five maps, [B, m 2^i, H / 2^i, W / 2^i], finest first
};

/// The U-Net of the deep-learned-features VT&R pipeline: an encoder of five DoubleConv stages
/// (widths m, 2m, 4m, 8m, 16m, 2x2 max-pooling between) and two decoders, one for keypoint logits
/// and one for scores (sigmoid). Descriptors are the encoder maps sampled at the keypoints
/// (31 m channels: 496 for m = 16). Image sides must be multiples of 16.
class UNetImpl : public torch::nn::Module {
 public:
  /// `input_divisor`: the network sees images shrunk by this factor (1 or 2; recorded with the
  /// model, applied by the extractor and the trainer).
  explicit UNetImpl(int width = 16, int input_divisor = 1);
  /// `images`: [B, 3, H, W] RGB in [0, 1].
  NetworkOutput forward(const torch::Tensor& images);

  int width() const { return width_; }
  int input_divisor() const { return input_divisor_; }
  /// Length of a descriptor: m + 2m + 4m + 8m + 16m.
  int descriptor_size() const { return 31 * width_; }

 private:
  int width_;
  int input_divisor_;
  std::vector<DoubleConv> encoder_;
  Decoder keypoint_decoder_{nullptr};
  Decoder score_decoder_{nullptr};
};
TORCH_MODULE(UNet);

/// The keypoint block: in each `window` x `window` window of `logits` ([B, 1, H, W], sides
/// multiples of the window; the network's is kWindow = 16), the softmax-weighted mean of the
/// window's pixel coordinates. Returns [B, N, 2] (u, v) pixel coordinates (centre of pixel (0, 0)
/// at (0, 0)), N = (H / window)(W / window), windows in row-major order. Differentiable in the
/// logits. A smaller window at inference gives more keypoints from the same logits.
torch::Tensor WindowKeypoints(const torch::Tensor& logits, int window = kWindow);

/// Bilinear samples of `map` ([B, C, h, w], a map of an image of `image_width` x
/// `image_height` pixels, possibly coarser) at pixel coordinates `points` ([B, N, 2] in the
/// image's pixels). The same as resizing the map to the image's size (corners not aligned) and
/// sampling it there (values clamp at the border). Returns [B, C, N].
torch::Tensor SampleAt(const torch::Tensor& map, const torch::Tensor& points, int image_width,
                       int image_height);

/// Samples `map` ([B, C, h, w], covering an image of `image_width` x `image_height` pixels, both
/// over 1) at pixel coordinates `points` ([B, N, 2]) as the paper's feature extraction does: the
/// map resized to the image's size (bilinear, corners not aligned), then read by grid_sample
/// (bilinear, corners not aligned, zero padding) at coordinates normalised by W - 1 and H - 1.
/// The two conventions disagree, so pixel u is read at u W / (W - 1) - 1/2 (half a pixel off at
/// the edges, exact at the centre), and within half a pixel of the border the read blends with
/// zeros. Computed from the four pixels around that position, each a bilinear read of the map, so
/// the full-size map is never made. Returns [B, C, N].
torch::Tensor ReferenceSampleAt(const torch::Tensor& map, const torch::Tensor& points,
                                int image_width, int image_height);

/// Descriptors normalised as the paper's extraction does, over their channels (dimension 1): minus
/// the mean, divided by the unbiased standard deviation (a constant descriptor becomes zeros).
torch::Tensor ReferenceNormalised(const torch::Tensor& descriptors);

/// Normalises descriptors over their channels (dimension 1 of [B, C, ...]): minus the mean,
/// divided by the standard deviation, so that the ZNCC of two descriptors is their dot product
/// divided by C.
torch::Tensor NormaliseDescriptors(const torch::Tensor& descriptors);

/// Descriptors at `points` ([B, N, 2] pixels): the encoder maps sampled there, concatenated and
/// normalised. Returns [B, C, N].
torch::Tensor DescriptorsAt(const std::vector<torch::Tensor>& encoder, const torch::Tensor& points,
                            int image_width, int image_height);

/// The dense descriptor map at every pixel of the image (the encoder maps resized to full size and
/// concatenated; not normalised, SoftMatch does that on the fly): [B, C, H, W]. Training only; at
/// 512x384 and m = 16 it is ~390 MB.
torch::Tensor DenseDescriptors(const std::vector<torch::Tensor>& encoder, int image_width,
                               int image_height);

/// An 8-bit RGB image (H x W x 3, row-major) as a [1, 3, H, W] float tensor in [0, 1].
torch::Tensor ImageTensor(const unsigned char* rgb, int width, int height);

/// Grey-world white balance of images [B, 3, H, W] in [0, 1]: each image's channels scaled so that
/// their means equal the mean of the three (the light taken as grey on average), clipped to
/// [0, 1]. A channel with a mean below 1/255 keeps its scale, so a black image stays black.
torch::Tensor GreyWorldBalanced(const torch::Tensor& images);

}  // namespace vtrb::localization::learned
