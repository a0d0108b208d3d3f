#include "eval/torch/evaluator_model.h"

#include <algorithm>
#include <set>
#include <utility>

#include <glog/logging.h>
#include <torch/nn/init.h>
#include <torch/nn/modules/activation.h>
#include <torch/nn/modules/conv.h>
#include <torch/nn/modules/dropout.h>
#include <torch/nn/modules/normalization.h>
#include <torch/nn/utils/rnn.h>

#include "pipeline/core/error.h"
#include "pipeline/core/hdf5_io.h"
#include "pipeline/core/npy_io.h"
#include "stages/nn/torch_runtime.h"

namespace comand::eval_torch {
namespace {

constexpr const char* kFormat = "comand-evaluator-weights";
constexpr const char* kVersion = "1";
constexpr double kLeakySlope = 0.2;
constexpr double kDropout = 0.2;

// T2M's init_weight: xavier-normal weights, zero biases.
void InitWeight(torch::nn::Module& module) {
  torch::NoGradGuard no_grad;
  for (auto& p : module.named_parameters(/*recurse=*/false)) {
    if (p.key() == "weight") torch::nn::init::xavier_normal_(p.value());
    if (p.key() == "bias") p.value().zero_();
  }
}

void InitAll(const std::shared_ptr<torch::nn::Module>& module) {
  module->apply([](torch::nn::Module& m) {
    if (m.as<torch::nn::Linear>() || m.as<torch::nn::Conv1d>()) InitWeight(m);
  });
}

torch::nn::Sequential OutputNet(int64_t input, int64_t hidden, int64_t out) {
  return torch::nn::Sequential(
      torch::nn::Linear(input, hidden),
      torch::nn::LayerNorm(torch::nn::LayerNormOptions({hidden})),
      torch::nn::LeakyReLU(
          torch::nn::LeakyReLUOptions().negative_slope(kLeakySlope)),
      torch::nn::Linear(hidden, out));
}

torch::nn::GRU BiGru(int64_t input, int64_t hidden) {
  return torch::nn::GRU(torch::nn::GRUOptions(input, hidden)
                            .batch_first(true)
                            .bidirectional(true));
}

// Runs the packed bidirectional GRU on `x` [B, S, H] with per-row `lengths`
// (any order): rows are sorted by length (descending, stable) for packing
// and the final states [h_fwd, h_bwd] come back in input order, [B, 2H].
torch::Tensor RunPackedBiGru(torch::nn::GRU& gru,
                             const torch::Tensor& hidden,
                             const torch::Tensor& x,
                             const torch::Tensor& lengths) {
  const int64_t b = x.size(0);
  TORCH_CHECK(lengths.dim() == 1 && lengths.size(0) == b,
              "expected one length per row, got lengths ",
              lengths.sizes(),
              " for ",
              b,
              " rows");
  const torch::Tensor cpu_lengths = lengths.to(torch::kCPU, torch::kInt64);
  if (b > 0) {
    const int64_t lo = cpu_lengths.min().item<int64_t>();
    const int64_t hi = cpu_lengths.max().item<int64_t>();
    TORCH_CHECK(lo >= 1 && hi <= x.size(1),
                "lengths must lie in [1, ",
                x.size(1),
                "], got [",
                lo,
                ", ",
                hi,
                "]");
  }
  auto sorted = torch::sort(cpu_lengths,
                            /*stable=*/true,
                            /*dim=*/0,
                            /*descending=*/true);
  const torch::Tensor order = std::get<1>(sorted);
  const torch::Tensor inverse = torch::argsort(order);
  const torch::Tensor xs = x.index_select(0, order.to(x.device()));
  const auto packed = torch::nn::utils::rnn::pack_padded_sequence(
      xs, std::get<0>(sorted), /*batch_first=*/true, /*enforce_sorted=*/true);
  const torch::Tensor h0 = hidden.repeat({1, b, 1}).contiguous();
  const torch::Tensor last =
      std::get<1>(gru->forward_with_packed_input(packed, h0));  // [2, B, H]
  const torch::Tensor cat = torch::cat({last[0], last[1]}, -1);
  return cat.index_select(0, inverse.to(x.device()));
}

std::string ShapeOf(const std::vector<int64_t>& shape) {
  return ShapeString(shape);
}

// Shape of `name`, which must have rank `rank`.
std::vector<int64_t> ShapeRank(const Hdf5Reader& r,
                               const std::string& name,
                               size_t rank) {
  if (!r.Has(name))
    throw InputError(r.path(), name, "tensor is missing from the weights file");
  std::vector<int64_t> s = r.Shape(name);
  if (s.size() != rank) {
    throw InputError(r.path(),
                     name,
                     "expected a rank-" + std::to_string(rank) +
                         " tensor, got shape " + ShapeOf(s));
  }
  return s;
}

void Expect(const Hdf5Reader& r,
            const std::string& name,
            bool ok,
            const std::string& what) {
  if (!ok) throw InputError(r.path(), name, what);
}

// Every parameter of a module with its state-dict key.
void LoadGroup(const Hdf5Reader& r,
               const std::string& group,
               torch::nn::Module& module) {
  torch::NoGradGuard no_grad;
  std::set<std::string> expected;
  for (auto& p : module.named_parameters()) {
    const std::string name = "/" + group + "/" + p.key();
    expected.insert(p.key());
    if (!r.Has(name)) {
      throw InputError(
          r.path(), name, "tensor is missing from the weights file");
    }
    const std::vector<int64_t> want = p.value().sizes().vec();
    std::vector<int64_t> got;
    const std::vector<float> data = r.ReadF32(name, {}, &got);
    if (got != want) {
      throw InputError(
          r.path(),
          name,
          "expected shape " + ShapeOf(want) + ", got " + ShapeOf(got));
    }
    p.value().copy_(torch::from_blob(
        const_cast<float*>(data.data()), want, torch::kFloat32));
  }
  for (const std::string& child : r.List("/" + group)) {
    if (!expected.count(child)) {
      throw InputError(
          r.path(),
          "/" + group + "/" + child,
          "unexpected tensor (not a parameter of the " + group + ")");
    }
  }
}

void SaveGroup(Hdf5Writer& w,
               const std::string& group,
               torch::nn::Module& module) {
  for (auto& p : module.named_parameters()) {
    const torch::Tensor t =
        p.value().detach().to(torch::kCPU, torch::kFloat32).contiguous();
    w.WriteF32(
        "/" + group + "/" + p.key(), t.sizes().vec(), t.data_ptr<float>());
  }
}

}  // namespace

// ---------------------------------------------------------------- networks

MovementConvEncoderImpl::MovementConvEncoderImpl(int64_t input_size,
                                                 int64_t hidden_size,
                                                 int64_t output_size) {
  const auto leaky = [] {
    return torch::nn::LeakyReLU(
        torch::nn::LeakyReLUOptions().negative_slope(kLeakySlope));
  };
  main = register_module(
      "main",
      torch::nn::Sequential(
          torch::nn::Conv1d(torch::nn::Conv1dOptions(input_size, hidden_size, 4)
                                .stride(2)
                                .padding(1)),
          torch::nn::Dropout(kDropout),
          leaky(),
          torch::nn::Conv1d(
              torch::nn::Conv1dOptions(hidden_size, output_size, 4)
                  .stride(2)
                  .padding(1)),
          torch::nn::Dropout(kDropout),
          leaky()));
  out_net =
      register_module("out_net", torch::nn::Linear(output_size, output_size));
  InitAll(main.ptr());
  InitAll(out_net.ptr());
}

torch::Tensor MovementConvEncoderImpl::forward(const torch::Tensor& inputs) {
  const torch::Tensor x = main->forward(inputs.permute({0, 2, 1}));
  return out_net->forward(x.permute({0, 2, 1}));
}

MotionEncoderBiGRUCoImpl::MotionEncoderBiGRUCoImpl(int64_t input_size,
                                                   int64_t hidden_size,
                                                   int64_t output_size) {
  input_emb =
      register_module("input_emb", torch::nn::Linear(input_size, hidden_size));
  gru = register_module("gru", BiGru(hidden_size, hidden_size));
  output_net = register_module(
      "output_net", OutputNet(2 * hidden_size, hidden_size, output_size));
  InitAll(input_emb.ptr());
  InitAll(output_net.ptr());
  hidden = register_parameter("hidden", torch::randn({2, 1, hidden_size}));
}

torch::Tensor MotionEncoderBiGRUCoImpl::forward(const torch::Tensor& inputs,
                                                const torch::Tensor& lengths) {
  const torch::Tensor embs = input_emb->forward(inputs);
  return output_net->forward(RunPackedBiGru(gru, hidden, embs, lengths));
}

TextEncoderBiGRUCoImpl::TextEncoderBiGRUCoImpl(int64_t word_size,
                                               int64_t pos_size,
                                               int64_t hidden_size,
                                               int64_t output_size) {
  pos_emb = register_module("pos_emb", torch::nn::Linear(pos_size, word_size));
  input_emb =
      register_module("input_emb", torch::nn::Linear(word_size, hidden_size));
  gru = register_module("gru", BiGru(hidden_size, hidden_size));
  output_net = register_module(
      "output_net", OutputNet(2 * hidden_size, hidden_size, output_size));
  InitAll(input_emb.ptr());
  InitAll(pos_emb.ptr());
  InitAll(output_net.ptr());
  hidden = register_parameter("hidden", torch::randn({2, 1, hidden_size}));
}

torch::Tensor TextEncoderBiGRUCoImpl::forward(const torch::Tensor& word_embs,
                                              const torch::Tensor& pos_onehot,
                                              const torch::Tensor& cap_lens) {
  const torch::Tensor inputs = word_embs + pos_emb->forward(pos_onehot);
  const torch::Tensor embs = input_emb->forward(inputs);
  return output_net->forward(RunPackedBiGru(gru, hidden, embs, cap_lens));
}

EvaluatorImpl::EvaluatorImpl(const EvaluatorSizes& s) : sizes(s) {
  movement_encoder = register_module(
      "movement_encoder",
      MovementConvEncoder(
          s.dim_pose - kFootContacts, s.movement_hidden, s.movement_latent));
  motion_encoder = register_module(
      "motion_encoder",
      MotionEncoderBiGRUCo(
          s.movement_latent, s.motion_hidden, s.embedding_size));
  text_encoder = register_module(
      "text_encoder",
      TextEncoderBiGRUCo(s.dim_word, kNumPos, s.text_hidden, s.embedding_size));
}

torch::Tensor EvaluatorImpl::EncodeMotion(const torch::Tensor& motions,
                                          const torch::Tensor& m_lens) {
  TORCH_CHECK(motions.dim() == 3 && motions.size(2) == sizes.dim_pose,
              "EncodeMotion: expected motions [B, T, ",
              sizes.dim_pose,
              "], got ",
              motions.sizes());
  TORCH_CHECK(m_lens.dim() == 1 && m_lens.size(0) == motions.size(0),
              "EncodeMotion: expected m_lens [",
              motions.size(0),
              "], got ",
              m_lens.sizes());
  const torch::Tensor poses =
      motions.slice(2, 0, sizes.dim_pose - kFootContacts);
  const torch::Tensor movements = movement_encoder->forward(poses);
  const torch::Tensor snippets =
      torch::div(m_lens.to(torch::kCPU, torch::kInt64), kUnitLength, "floor");
  return motion_encoder->forward(movements, snippets);
}

torch::Tensor EvaluatorImpl::EncodeText(const torch::Tensor& words,
                                        const torch::Tensor& pos,
                                        const torch::Tensor& cap_lens) {
  TORCH_CHECK(words.dim() == 3 && words.size(2) == sizes.dim_word,
              "EncodeText: expected words [B, L, ",
              sizes.dim_word,
              "], got ",
              words.sizes());
  TORCH_CHECK(pos.dim() == 3 && pos.size(0) == words.size(0) &&
                  pos.size(1) == words.size(1) && pos.size(2) == kNumPos,
              "EncodeText: expected pos [",
              words.size(0),
              ", ",
              words.size(1),
              ", 15], got ",
              pos.sizes());
  return text_encoder->forward(words, pos, cap_lens);
}

// ---------------------------------------------------------------- word table

WordTable::WordTable(std::vector<std::string> words,
                     std::vector<float> vectors,
                     int64_t dim,
                     const std::string& source)
    : words_(std::move(words)), vectors_(std::move(vectors)), dim_(dim) {
  if (dim_ <= 0 || static_cast<int64_t>(vectors_.size()) !=
                       static_cast<int64_t>(words_.size()) * dim_) {
    throw InputError(source,
                     "/words/vectors",
                     "expected " + std::to_string(words_.size()) + " rows of " +
                         std::to_string(dim_) + " floats");
  }
  for (size_t i = 0; i < words_.size(); ++i) {
    if (!index_.emplace(words_[i], static_cast<int64_t>(i)).second)
      throw InputError(
          source, "/words/words", "duplicate word '" + words_[i] + "'");
  }
  for (const char* w : {"sos", "eos", "unk"}) {
    if (!index_.count(w))
      throw InputError(
          source, "/words/words", std::string("no '") + w + "' word");
  }
}

int64_t WordTable::Find(const std::string& word) const {
  const auto it = index_.find(word);
  return it == index_.end() ? -1 : it->second;
}

int64_t WordTable::Index(const std::string& word) const {
  const int64_t i = Find(word);
  return i >= 0 ? i : index_.at("unk");
}

// ---------------------------------------------------------------- weights file

EvaluatorSizes ReadEvaluatorSizes(const std::string& path) {
  const Hdf5Reader r(path);
  EvaluatorSizes s;
  const auto m0 = ShapeRank(r, "/movement_encoder/main.0.weight", 3);
  const auto m3 = ShapeRank(r, "/movement_encoder/main.3.weight", 3);
  Expect(r,
         "/movement_encoder/main.0.weight",
         m0[2] == 4,
         "expected kernel size 4, got shape " + ShapeOf(m0));
  Expect(r,
         "/movement_encoder/main.3.weight",
         m3[2] == 4 && m3[1] == m0[0],
         "expected [L, " + std::to_string(m0[0]) + ", 4], got " + ShapeOf(m3));
  s.dim_pose = m0[1] + kFootContacts;
  s.movement_hidden = m0[0];
  s.movement_latent = m3[0];
  const auto mi = ShapeRank(r, "/motion_encoder/input_emb.weight", 2);
  Expect(r,
         "/motion_encoder/input_emb.weight",
         mi[1] == s.movement_latent,
         "expected [H, " + std::to_string(s.movement_latent) +
             "] (the movement encoder's width), got " + ShapeOf(mi));
  s.motion_hidden = mi[0];
  const auto mo = ShapeRank(r, "/motion_encoder/output_net.3.weight", 2);
  s.embedding_size = mo[0];
  const auto tp = ShapeRank(r, "/text_encoder/pos_emb.weight", 2);
  Expect(r,
         "/text_encoder/pos_emb.weight",
         tp[1] == kNumPos,
         "expected [D, 15] (15 POS classes), got " + ShapeOf(tp));
  s.dim_word = tp[0];
  const auto ti = ShapeRank(r, "/text_encoder/input_emb.weight", 2);
  Expect(
      r,
      "/text_encoder/input_emb.weight",
      ti[1] == s.dim_word,
      "expected [H, " + std::to_string(s.dim_word) + "], got " + ShapeOf(ti));
  s.text_hidden = ti[0];
  const auto to = ShapeRank(r, "/text_encoder/output_net.3.weight", 2);
  Expect(r,
         "/text_encoder/output_net.3.weight",
         to[0] == s.embedding_size,
         "the text embedding (" + std::to_string(to[0]) +
             ") must be as wide as the motion embedding (" +
             std::to_string(s.embedding_size) + ")");
  if (r.HasAttribute("/", "unit_length")) {
    const std::string unit = r.ReadAttribute("/", "unit_length");
    Expect(r,
           "unit_length",
           unit == std::to_string(kUnitLength),
           "weights for unit length " + unit + ", this build uses 4");
  }
  return s;
}

Evaluator LoadEvaluatorWeights(const std::string& path, WeightsExtras* extras) {
  const EvaluatorSizes sizes = ReadEvaluatorSizes(path);
  Evaluator model(sizes);
  const Hdf5Reader r(path);
  LoadGroup(r, "movement_encoder", *model->movement_encoder);
  LoadGroup(r, "motion_encoder", *model->motion_encoder);
  LoadGroup(r, "text_encoder", *model->text_encoder);
  model->eval();
  if (extras != nullptr) {
    *extras = WeightsExtras();
    if (r.Has("/stats/mean") || r.Has("/stats/std")) {
      extras->mean = r.ReadF32("/stats/mean", {sizes.dim_pose});
      extras->std = r.ReadF32("/stats/std", {sizes.dim_pose});
    }
    if (r.Has("/words/words") || r.Has("/words/vectors")) {
      std::vector<std::string> words = r.ReadStrings("/words/words");
      std::vector<float> vectors =
          r.ReadF32("/words/vectors",
                    {static_cast<int64_t>(words.size()), sizes.dim_word});
      extras->words =
          WordTable(std::move(words), std::move(vectors), sizes.dim_word, path);
    }
    if (r.HasAttribute("/", "source"))
      extras->source = r.ReadAttribute("/", "source");
  }
  return model;
}

void SaveEvaluatorWeights(const std::string& path,
                          Evaluator model,
                          const WeightsExtras& extras) {
  const EvaluatorSizes& s = model->sizes;
  Hdf5Writer w(path);
  SaveGroup(w, "movement_encoder", *model->movement_encoder);
  SaveGroup(w, "motion_encoder", *model->motion_encoder);
  SaveGroup(w, "text_encoder", *model->text_encoder);
  if (!extras.mean.empty()) {
    CHECK_EQ(static_cast<int64_t>(extras.mean.size()), s.dim_pose);
    CHECK_EQ(extras.std.size(), extras.mean.size());
    w.WriteVector("/stats/mean", extras.mean);
    w.WriteVector("/stats/std", extras.std);
  }
  if (!extras.words.empty()) {
    CHECK_EQ(extras.words.Dim(), s.dim_word);
    w.WriteStrings("/words/words", extras.words.words());
    w.WriteF32("/words/vectors",
               {extras.words.Size(), extras.words.Dim()},
               extras.words.vectors().data());
  }
  w.SetAttribute("/", "format", kFormat);
  w.SetAttribute("/", "version", kVersion);
  w.SetAttribute("/", "unit_length", std::to_string(kUnitLength));
  w.SetAttribute("/", "max_text_len", std::to_string(kMaxTextLen));
  w.SetAttribute("/", "source", extras.source);
  w.SetAttribute("/", "dim_pose", std::to_string(s.dim_pose));
  w.SetAttribute("/", "dim_word", std::to_string(s.dim_word));
  w.SetAttribute("/", "movement_hidden", std::to_string(s.movement_hidden));
  w.SetAttribute("/", "movement_latent", std::to_string(s.movement_latent));
  w.SetAttribute("/", "motion_hidden", std::to_string(s.motion_hidden));
  w.SetAttribute("/", "text_hidden", std::to_string(s.text_hidden));
  w.SetAttribute("/", "embedding_size", std::to_string(s.embedding_size));
  w.Commit();
}

// ---------------------------------------------------------------- embed

namespace {

torch::Tensor FloatTensor(std::vector<float>& data,
                          const std::vector<int64_t>& shape) {
  return torch::from_blob(data.data(), shape, torch::kFloat32);
}

// Lengths in [lo, hi]; throws naming the file and the first bad row.
void CheckLengths(const std::string& path,
                  const std::vector<int64_t>& lengths,
                  int64_t lo,
                  int64_t hi,
                  const std::string& what) {
  for (size_t i = 0; i < lengths.size(); ++i) {
    if (lengths[i] < lo || lengths[i] > hi) {
      throw InputError(path,
                       "row " + std::to_string(i),
                       what + " " + std::to_string(lengths[i]) +
                           " is out of range [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "]");
    }
  }
}

void WriteEmbeddings(const std::string& path, const torch::Tensor& e) {
  const torch::Tensor c = e.to(torch::kCPU, torch::kFloat32).contiguous();
  WriteNpyF32(path, c.sizes().vec(), c.data_ptr<float>());
}

// Embeds the normalised motions of f.motions [B, T, D] (lengths f.m_lens) in
// chunks of `chunk` and writes f.motion_out [B, E].
void EmbedMotions(const EmbedFiles& f,
                  Evaluator& model,
                  torch::Device device,
                  int64_t chunk) {
  const EvaluatorSizes& s = model->sizes;
  std::vector<int64_t> shape;
  std::vector<float> motions = ReadNpyAsFloat(f.motions, {}, true, &shape);
  if (shape.size() != 3 || shape[2] != s.dim_pose || shape[1] < kUnitLength) {
    throw InputError(f.motions,
                     "",
                     "expected normalised motions [B, T, " +
                         std::to_string(s.dim_pose) + "] with T >= 4, got " +
                         ShapeString(shape));
  }
  const int64_t b = shape[0], t = shape[1];
  const std::vector<int64_t> m_lens = ReadNpyAsInt64(f.m_lens, {b}, nullptr);
  CheckLengths(f.m_lens, m_lens, kUnitLength, t, "motion length");
  const torch::Tensor motion_t = FloatTensor(motions, shape);
  const torch::Tensor m_len_t =
      torch::tensor(m_lens, torch::TensorOptions().dtype(torch::kInt64));
  std::vector<torch::Tensor> motion_out;
  for (int64_t i = 0; i < b; i += chunk) {
    const int64_t n = std::min(chunk, b - i);
    motion_out.push_back(model
                             ->EncodeMotion(motion_t.narrow(0, i, n).to(device),
                                            m_len_t.narrow(0, i, n))
                             .cpu());
  }
  WriteEmbeddings(
      f.motion_out,
      b > 0 ? torch::cat(motion_out) : torch::zeros({0, s.embedding_size}));
}

// Embeds the captions of f.words [B, L, W], f.pos and f.cap_lens in chunks
// of `chunk` and writes f.text_out [B, E].
void EmbedTexts(const EmbedFiles& f,
                Evaluator& model,
                torch::Device device,
                int64_t chunk) {
  const EvaluatorSizes& s = model->sizes;
  std::vector<int64_t> wshape, pshape;
  std::vector<float> words = ReadNpyAsFloat(f.words, {}, true, &wshape);
  if (wshape.size() != 3 || wshape[2] != s.dim_word || wshape[1] < 1) {
    throw InputError(f.words,
                     "",
                     "expected word vectors [B, L, " +
                         std::to_string(s.dim_word) +
                         "] (the weights' word "
                         "dimension), got " +
                         ShapeString(wshape));
  }
  const int64_t bt = wshape[0], l = wshape[1];
  std::vector<float> pos =
      ReadNpyAsFloat(f.pos, {bt, l, kNumPos}, true, &pshape);
  const std::vector<int64_t> cap_lens =
      ReadNpyAsInt64(f.cap_lens, {bt}, nullptr);
  CheckLengths(f.cap_lens, cap_lens, 1, l, "caption length");
  const torch::Tensor words_t = FloatTensor(words, wshape);
  const torch::Tensor pos_t = FloatTensor(pos, pshape);
  const torch::Tensor cap_t =
      torch::tensor(cap_lens, torch::TensorOptions().dtype(torch::kInt64));
  std::vector<torch::Tensor> text_out;
  for (int64_t i = 0; i < bt; i += chunk) {
    const int64_t n = std::min(chunk, bt - i);
    text_out.push_back(model
                           ->EncodeText(words_t.narrow(0, i, n).to(device),
                                        pos_t.narrow(0, i, n).to(device),
                                        cap_t.narrow(0, i, n))
                           .cpu());
  }
  WriteEmbeddings(
      f.text_out,
      bt > 0 ? torch::cat(text_out) : torch::zeros({0, s.embedding_size}));
}

}  // namespace

void RunEmbed(const EmbedFiles& f) {
  const bool any_text = !f.words.empty() || !f.pos.empty() ||
                        !f.cap_lens.empty() || !f.text_out.empty();
  const bool all_text = !f.words.empty() && !f.pos.empty() &&
                        !f.cap_lens.empty() && !f.text_out.empty();
  if (any_text && !all_text) {
    throw InputError("--words/--pos/--cap-lens/--text-out",
                     "",
                     "the text side needs all four options");
  }
  const torch::Device device = torch_stages::ParseDevice("--device", f.device);
  Evaluator model = LoadEvaluatorWeights(f.weights);
  model->to(device);
  model->eval();
  torch::NoGradGuard no_grad;
  const int64_t chunk = std::max<int64_t>(1, f.batch_size);
  EmbedMotions(f, model, device, chunk);
  if (all_text) EmbedTexts(f, model, device, chunk);
}

}  // namespace comand::eval_torch
