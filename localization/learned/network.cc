#include "localization/learned/network.h"

#include "robot/util/check.h"

namespace vtrb::localization::learned {

namespace F = torch::nn::functional;

DoubleConvImpl::DoubleConvImpl(int in_channels, int out_channels) {
  for (int i = 0; i < 2; ++i) {
    layers_->push_back(torch::nn::Conv2d(
        torch::nn::Conv2dOptions(i == 0 ? in_channels : out_channels, out_channels, 3)
            .padding(1)
            .bias(false)));
    layers_->push_back(torch::nn::BatchNorm2d(out_channels));
    layers_->push_back(torch::nn::ReLU(torch::nn::ReLUOptions().inplace(true)));
  }
  register_module("layers", layers_);
}

torch::Tensor DoubleConvImpl::forward(const torch::Tensor& x) { return layers_->forward(x); }

DecoderImpl::DecoderImpl(int width) {
  // Step i joins the map of width 2^(4-i) m (upsampled) with the skip of width 2^(3-i) m.
  for (int i = 0; i < 4; ++i) {
    const int below = width << (4 - i);
    const int skip = width << (3 - i);
    steps_->push_back(DoubleConv(below + skip, skip));
  }
  register_module("steps", steps_);
  head_ = register_module("head", torch::nn::Conv2d(torch::nn::Conv2dOptions(width, 1, 1)));
}

torch::Tensor DecoderImpl::forward(const std::vector<torch::Tensor>& encoder) {
  torch::Tensor x = encoder[4];
  for (int i = 0; i < 4; ++i) {
    const torch::Tensor& skip = encoder[3 - i];
    x = F::interpolate(x, F::InterpolateFuncOptions()
                              .size(std::vector<int64_t>{skip.size(2), skip.size(3)})
                              .mode(torch::kBilinear)
                              .align_corners(true));
    x = steps_[i]->as<DoubleConv>()->forward(torch::cat({x, skip}, 1));
  }
  return head_->forward(x);
}

UNetImpl::UNetImpl(int width, int input_divisor) : width_(width), input_divisor_(input_divisor) {
  VTRB_CHECK(width >= 1);
  VTRB_CHECK(input_divisor == 1 || input_divisor == 2);
  for (int i = 0; i < 5; ++i) {
    const int in = i == 0 ? 3 : width << (i - 1);
    encoder_.push_back(register_module("encoder" + std::to_string(i), DoubleConv(in, width << i)));
  }
  keypoint_decoder_ = register_module("keypoint_decoder", Decoder(width));
  score_decoder_ = register_module("score_decoder", Decoder(width));

  // Convolution weights in the channels-last layout: oneDNN's convolutions run several times
  // faster on it than on the default layout on CPUs.
  torch::NoGradGuard no_grad;
  for (torch::Tensor& parameter : parameters()) {
    if (parameter.dim() == 4) {
      parameter.set_data(parameter.contiguous(torch::MemoryFormat::ChannelsLast));
    }
  }
}

NetworkOutput UNetImpl::forward(const torch::Tensor& images) {
  VTRB_CHECK(images.dim() == 4 && images.size(1) == 3);
  VTRB_CHECK(images.size(2) % kWindow == 0 && images.size(3) % kWindow == 0);
  NetworkOutput out;
  torch::Tensor x = images.contiguous(torch::MemoryFormat::ChannelsLast);
  for (int i = 0; i < 5; ++i) {
    if (i > 0) x = F::max_pool2d(x, F::MaxPool2dFuncOptions(2));
    x = encoder_[i]->forward(x);
    out.encoder.push_back(x);
  }
  out.keypoint_logits = keypoint_decoder_->forward(out.encoder);
  out.scores = torch::sigmoid(score_decoder_->forward(out.encoder));
  return out;
}

torch::Tensor WindowKeypoints(const torch::Tensor& logits, int window) {
  const int64_t batch = logits.size(0);
  const int64_t height = logits.size(2);
  const int64_t width = logits.size(3);
  VTRB_CHECK(window >= 1 && height % window == 0 && width % window == 0);
  const int64_t rows = height / window;
  const int64_t cols = width / window;

  // Windows as rows of window^2 logits: [B, rows * cols, window^2], softmax over each window.
  const torch::Tensor windows = logits.reshape({batch, rows, window, cols, window})
                                    .permute({0, 1, 3, 2, 4})
                                    .reshape({batch, rows * cols, window * window});
  const torch::Tensor weights = torch::softmax(windows, -1);

  // Pixel coordinates of each window's pixels, [N, window^2] for u and v.
  const auto options = logits.options();
  const torch::Tensor offset = torch::arange(window, options);
  const torch::Tensor in_u = offset.repeat({window});           // column within the window
  const torch::Tensor in_v = offset.repeat_interleave(window);  // row within the window
  const torch::Tensor origin_u = (torch::arange(cols, options) * window).repeat({rows});
  const torch::Tensor origin_v = (torch::arange(rows, options) * window).repeat_interleave(cols);
  const torch::Tensor u = origin_u.unsqueeze(1) + in_u.unsqueeze(0);
  const torch::Tensor v = origin_v.unsqueeze(1) + in_v.unsqueeze(0);

  // Softmax-weighted mean coordinates.
  return torch::stack({(weights * u).sum(-1), (weights * v).sum(-1)}, -1);
}

torch::Tensor SampleAt(const torch::Tensor& map, const torch::Tensor& points, int image_width,
                       int image_height) {
  // grid_sample with corners not aligned maps normalised -1 and 1 to the image's outer pixel
  // edges, so pixel u sits at (2u + 1) / W - 1 on every map resolution; border padding clamps as
  // a bilinear resize does.
  const torch::Tensor u = (2.0 * points.select(-1, 0) + 1.0) / image_width - 1.0;
  const torch::Tensor v = (2.0 * points.select(-1, 1) + 1.0) / image_height - 1.0;
  const torch::Tensor grid = torch::stack({u, v}, -1).unsqueeze(1);  // [B, 1, N, 2]
  return F::grid_sample(map, grid,
                        F::GridSampleFuncOptions()
                            .mode(torch::kBilinear)
                            .padding_mode(torch::kBorder)
                            .align_corners(false))
      .squeeze(2);
}

torch::Tensor ReferenceSampleAt(const torch::Tensor& map, const torch::Tensor& points,
                                int image_width, int image_height) {
  VTRB_CHECK(image_width > 1 && image_height > 1);
  // The read position in the full-size map, computed as grid_sample computes it from coordinates
  // normalised by W - 1: ((2 u / (W - 1) - 1 + 1) W - 1) / 2.
  const auto position = [&](const torch::Tensor& pixel, int size) {
    const torch::Tensor normalised = pixel * 2.0 / (size - 1) - 1.0;
    return ((normalised + 1.0) * size - 1.0) / 2.0;
  };
  const torch::Tensor x = position(points.select(-1, 0), image_width);   // [B, N]
  const torch::Tensor y = position(points.select(-1, 1), image_height);  // [B, N]
  const torch::Tensor x0 = x.floor();
  const torch::Tensor y0 = y.floor();

  // Each of the four pixels around the position: its bilinear weight, zero outside the image, and
  // its value in the full-size map (SampleAt at a pixel centre reads what the resize writes there).
  torch::Tensor sum;
  for (int corner = 0; corner < 4; ++corner) {
    const torch::Tensor cx = x0 + (corner & 1);
    const torch::Tensor cy = y0 + (corner >> 1);
    const torch::Tensor wx = (corner & 1) ? x - x0 : x0 + 1.0 - x;
    const torch::Tensor wy = (corner >> 1) ? y - y0 : y0 + 1.0 - y;
    const torch::Tensor inside =
        (cx >= 0) & (cx <= image_width - 1) & (cy >= 0) & (cy <= image_height - 1);
    const torch::Tensor weight = torch::where(inside, wx * wy, torch::zeros_like(wx));
    const torch::Tensor pixel = torch::stack(
        {cx.clamp(0, image_width - 1), cy.clamp(0, image_height - 1)}, -1);  // [B, N, 2]
    const torch::Tensor term =
        SampleAt(map, pixel, image_width, image_height) * weight.unsqueeze(1);  // [B, C, N]
    sum = corner == 0 ? term : sum + term;
  }
  return sum;
}

torch::Tensor ReferenceNormalised(const torch::Tensor& descriptors) {
  const torch::Tensor centred = descriptors - descriptors.mean(1, /*keepdim=*/true);
  const torch::Tensor deviation = descriptors.std(1, /*unbiased=*/true, /*keepdim=*/true);
  return centred / deviation.clamp_min(1e-12);
}

torch::Tensor NormaliseDescriptors(const torch::Tensor& descriptors) {
  const torch::Tensor mean = descriptors.mean(1, /*keepdim=*/true);
  const torch::Tensor centred = descriptors - mean;
  const torch::Tensor std = (centred.pow(2).mean(1, /*keepdim=*/true) + 1e-8).sqrt();
  return centred / std;
}

torch::Tensor DescriptorsAt(const std::vector<torch::Tensor>& encoder, const torch::Tensor& points,
                            int image_width, int image_height) {
  std::vector<torch::Tensor> parts;
  for (const torch::Tensor& map : encoder) {
    parts.push_back(SampleAt(map, points, image_width, image_height));
  }
  return NormaliseDescriptors(torch::cat(parts, 1));
}

torch::Tensor DenseDescriptors(const std::vector<torch::Tensor>& encoder, int image_width,
                               int image_height) {
  std::vector<torch::Tensor> parts;
  for (const torch::Tensor& map : encoder) {
    parts.push_back(
        map.size(2) == image_height && map.size(3) == image_width
            ? map
            : F::interpolate(map, F::InterpolateFuncOptions()
                                      .size(std::vector<int64_t>{image_height, image_width})
                                      .mode(torch::kBilinear)
                                      .align_corners(false)));
  }
  return torch::cat(parts, 1);
}

torch::Tensor ImageTensor(const unsigned char* rgb, int width, int height) {
  const torch::Tensor bytes =
      torch::from_blob(const_cast<unsigned char*>(rgb), {height, width, 3}, torch::kUInt8);
  return bytes.permute({2, 0, 1}).unsqueeze(0).to(torch::kFloat32).div(255.0).contiguous();
}

torch::Tensor GreyWorldBalanced(const torch::Tensor& images) {
  const torch::Tensor means = images.mean({2, 3}, /*keepdim=*/true);  // [B, 3, 1, 1]
  const torch::Tensor grey = means.mean(1, /*keepdim=*/true);
  const torch::Tensor gains = torch::where(
      means >= 1.0 / 255.0, grey / means.clamp_min(1.0 / 255.0), torch::ones_like(means));
  return (images * gains).clamp(0.0, 1.0);
}

}  // namespace vtrb::localization::learned
