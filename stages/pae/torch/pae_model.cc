#include "stages/pae/torch/pae_model.h"

#include <array>
#include <cmath>

#include <torch/fft.h>

namespace comand::torch_stages {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kFftEpsilon = 1e-8;  // models.md §1.2 guard

torch::nn::Conv1d MakeConv(int64_t in, int64_t out, int64_t window) {
  return torch::nn::Conv1d(
      torch::nn::Conv1dOptions(in, out, window).padding((window - 1) / 2));
}

torch::nn::LayerNorm MakeTimeNorm(int64_t window) {
  return torch::nn::LayerNorm(torch::nn::LayerNormOptions({window}).eps(1e-5));
}

// One 'same' convolution of the network (kernel Tw, padding (Tw − 1)/2). On
// the CPU it runs as the equivalent conv2d over [B, C, 1, Tw] in the
// channels-last layout: oneDNN's kernels for that layout take about half
// the time of the plain conv1d for this network's shapes (67 -> 22 forward
// and backward: 3.4 against 7.0 ms on one thread of this project's CPU; see
// bench/torch/bench_pae.cc). The result is the same function in float32
// and comes back as a [B, C_out, Tw] view with channels-last strides.
torch::Tensor SameConv(torch::nn::Conv1d& conv, const torch::Tensor& x) {
  if (!x.device().is_cpu()) return conv(x);
  constexpr auto kChannelsLast = at::MemoryFormat::ChannelsLast;
  const torch::Tensor& w = conv->weight;  // [out, in, Tw]
  const std::array<int64_t, 2> stride = {1, 1};
  const std::array<int64_t, 2> padding = {0, (w.size(2) - 1) / 2};
  return torch::conv2d(x.unsqueeze(2).contiguous(kChannelsLast),
                       w.unsqueeze(2).contiguous(kChannelsLast),
                       conv->bias,
                       stride,
                       padding)
      .squeeze(2);
}

}  // namespace

torch::Tensor NonPhasicLatent(const PaeParameters& parameters) {
  return torch::cat(
      {parameters.amplitude, parameters.frequency, parameters.offset}, -1);
}

PeriodicAutoencoderImpl::PeriodicAutoencoderImpl(const PaeOptions& options)
    : options(options) {
  const int64_t d = options.input_channels;
  const int64_t h = options.hidden_channels;
  const int64_t c = options.latent_channels;
  const int64_t tw = options.window_length;
  TORCH_CHECK(tw > 1 && tw % 2 == 1,
              "PeriodicAutoencoder: window_length must be odd and > 1, got ",
              tw);
  // Registration order = parameter order = checkpoint order.
  encoder_conv1 = register_module("encoder_conv1", MakeConv(d, h, tw));
  encoder_norm = register_module("encoder_norm", MakeTimeNorm(tw));
  encoder_conv2 = register_module("encoder_conv2", MakeConv(h, c, tw));
  // C separate Linear(Tw -> 2) layers as one batch, nn::Linear's init.
  const double bound = 1.0 / std::sqrt(static_cast<double>(tw));
  phase_weight = register_parameter(
      "phase_weight", torch::empty({c, 2, tw}).uniform_(-bound, bound));
  phase_bias = register_parameter("phase_bias",
                                  torch::empty({c, 2}).uniform_(-bound, bound));
  decoder_conv1 = register_module("decoder_conv1", MakeConv(c, h, tw));
  decoder_norm = register_module("decoder_norm", MakeTimeNorm(tw));
  decoder_conv2 = register_module("decoder_conv2", MakeConv(h, d, tw));

  const double half = options.window_seconds / 2.0;
  time_axis_ = register_buffer("time_axis", torch::linspace(-half, half, tw));
  bin_hz_ = register_buffer(
      "bin_hz",
      torch::arange(1, tw / 2 + 1, torch::kFloat32) / options.window_seconds);
}

void PeriodicAutoencoderImpl::CheckInput(const torch::Tensor& x,
                                         const char* what) const {
  TORCH_CHECK(x.dim() == 3 && x.size(0) > 0 &&
                  x.size(1) == options.input_channels &&
                  x.size(2) == options.window_length,
              "PeriodicAutoencoder::",
              what,
              ": expected input shape [B, ",
              options.input_channels,
              ", ",
              options.window_length,
              "], got ",
              x.sizes());
  TORCH_CHECK(x.scalar_type() == torch::kFloat32,
              "PeriodicAutoencoder::",
              what,
              ": expected float32 input, got ",
              x.scalar_type());
}

torch::Tensor PeriodicAutoencoderImpl::EncodeCurves(const torch::Tensor& x) {
  CheckInput(x, "EncodeCurves");
  return Encoder(x);
}

torch::Tensor PeriodicAutoencoderImpl::Encoder(const torch::Tensor& x) {
  return SameConv(encoder_conv2,
                  torch::elu(encoder_norm(SameConv(encoder_conv1, x))));
}

void PeriodicAutoencoderImpl::FftParameters(const torch::Tensor& z,
                                            PaeParameters* out) const {
  const int64_t tw = options.window_length;
  TORCH_CHECK(
      z.dim() == 3 && z.size(1) == options.latent_channels && z.size(2) == tw,
      "PeriodicAutoencoder::FftParameters: expected z of shape [B, ",
      options.latent_channels,
      ", ",
      tw,
      "], got ",
      z.sizes());
  const torch::Tensor spectrum = torch::fft::rfft(z, c10::nullopt, -1);
  const torch::Tensor re = torch::real(spectrum);  // [B, C, Tw/2 + 1]
  const torch::Tensor im = torch::imag(spectrum);
  const torch::Tensor re_ac = re.slice(-1, 1);
  const torch::Tensor im_ac = im.slice(-1, 1);
  // Re² + Im², not abs()²: abs has an infinite gradient at 0 (§1.2).
  const torch::Tensor power = re_ac * re_ac + im_ac * im_ac;
  const torch::Tensor total = power.sum(-1);  // [B, C]
  out->frequency = (power * bin_hz_).sum(-1) / (total + kFftEpsilon);
  out->amplitude =
      torch::sqrt(total + kFftEpsilon) * (2.0 / static_cast<double>(tw));
  out->offset = re.select(-1, 0) / static_cast<double>(tw);
}

torch::Tensor PeriodicAutoencoderImpl::Phase(const torch::Tensor& z) const {
  // v[b, c, k] = bias[c, k] + Σ_t z[b, c, t] W[c, k, t]: the C Linear(Tw ->
  // 2) layers as one batched product over c, [C, B, 2].
  const torch::Tensor v = torch::baddbmm(
      phase_bias.unsqueeze(1), z.transpose(0, 1), phase_weight.transpose(1, 2));
  return (torch::atan2(v.select(-1, 1), v.select(-1, 0)) / kTwoPi)
      .transpose(0, 1)
      .contiguous();
}

torch::Tensor PeriodicAutoencoderImpl::Sinusoid(
    const PaeParameters& parameters) const {
  const torch::Tensor argument =
      parameters.frequency.unsqueeze(-1) * time_axis_ +
      parameters.phase.unsqueeze(-1);
  return parameters.amplitude.unsqueeze(-1) * torch::sin(kTwoPi * argument) +
         parameters.offset.unsqueeze(-1);
}

PaeParameters PeriodicAutoencoderImpl::Encode(const torch::Tensor& x) {
  CheckInput(x, "Encode");
  const torch::Tensor z = Encoder(x);
  PaeParameters parameters;
  FftParameters(z, &parameters);
  parameters.phase = Phase(z);
  return parameters;
}

PaeOutput PeriodicAutoencoderImpl::forward(const torch::Tensor& x) {
  CheckInput(x, "forward");
  PaeOutput out;
  out.z = Encoder(x);
  PaeParameters parameters;
  FftParameters(out.z, &parameters);
  parameters.phase = Phase(out.z);
  out.signal = Sinusoid(parameters);
  out.reconstruction =
      SameConv(decoder_conv2,
               torch::elu(decoder_norm(SameConv(decoder_conv1, out.signal))));
  out.amplitude = std::move(parameters.amplitude);
  out.frequency = std::move(parameters.frequency);
  out.offset = std::move(parameters.offset);
  out.phase = std::move(parameters.phase);
  return out;
}

}  // namespace comand::torch_stages
