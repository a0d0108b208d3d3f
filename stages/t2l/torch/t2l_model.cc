#include "stages/t2l/torch/t2l_model.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>

#include <torch/nn/functional/loss.h>
#include <torch/serialize.h>

#include "pipeline/core/error.h"
#include "pipeline/core/text/captions.h"

namespace comand::torch_stages {
namespace {

std::vector<std::string> LowerWords(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  std::string w;
  while (in >> w) {
    std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) {
      return static_cast<char>(std::tolower(c));
    });
    out.push_back(w);
  }
  return out;
}

TransformerSizes SizesOf(const T2lOptions& o) {
  TransformerSizes s;
  s.model_dim = o.model_dim;
  s.ff_dim = o.ff_dim;
  s.num_layers = o.num_layers;
  s.num_heads = o.num_heads;
  s.dropout = o.dropout;
  return s;
}

}  // namespace

int64_t HashBucket(const std::string& word, int64_t buckets) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : word) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return static_cast<int64_t>(h % static_cast<uint64_t>(buckets));
}

T2lTextBackend::T2lTextBackend(const T2lOptions& o,
                               const std::string& word_vectors_path)
    : options(o) {
  if (o.text_features == "word_vectors") {
    table_ = std::make_unique<text::WordVectors>(
        word_vectors_path.empty() ? text::DefaultWordVectorsPath()
                                  : word_vectors_path);
    if (table_->Dim() != o.text_dim) {
      throw InputError(table_->path(),
                       "/vectors",
                       "expected " + std::to_string(o.text_dim) +
                           "-d vectors, got " + std::to_string(table_->Dim()));
    }
  }
}

std::vector<std::string> T2lTextBackend::Words(
    const stages::StoredCaption& caption) const {
  if (table_ && !caption.tokens.empty()) {
    std::vector<std::string> out;
    for (const auto& t : text::ParseTokens("caption", caption.tokens))
      out.push_back(t.word);
    return out;
  }
  return LowerWords(caption.text);
}

std::vector<int64_t> T2lTextBackend::Encode(
    const std::vector<std::string>& words) const {
  std::vector<int64_t> out;
  if (table_) {
    for (const auto& w : words) out.push_back(table_->Index(w));
    return out;
  }
  out.push_back(options.hash_buckets);  // [CLS]
  for (const auto& w : words)
    out.push_back(HashBucket(w, options.hash_buckets));
  out.push_back(options.hash_buckets + 1);  // [SEP]
  return out;
}

T2lText T2lTextBackend::Batch(
    const std::vector<const std::vector<int64_t>*>& encoded,
    torch::Device device) const {
  const int64_t b = static_cast<int64_t>(encoded.size());
  int64_t l = 0;
  for (const auto* e : encoded) l = std::max<int64_t>(l, e->size());
  T2lText t;
  torch::Tensor valid = torch::zeros({b, l}, torch::kBool);
  bool* v = valid.data_ptr<bool>();
  if (table_) {
    const int64_t d = table_->Dim();
    torch::Tensor f = torch::zeros({b, l, d});
    float* p = f.data_ptr<float>();
    for (int64_t s = 0; s < b; ++s) {
      for (size_t k = 0; k < encoded[s]->size(); ++k) {
        const float* row = table_->Vector((*encoded[s])[k]);
        std::copy(row, row + d, p + (s * l + static_cast<int64_t>(k)) * d);
        v[s * l + static_cast<int64_t>(k)] = true;
      }
    }
    t.features = f.to(device);
  } else {
    torch::Tensor ids = torch::zeros({b, l}, torch::kInt64);
    int64_t* p = ids.data_ptr<int64_t>();
    for (int64_t s = 0; s < b; ++s) {
      for (size_t k = 0; k < encoded[s]->size(); ++k) {
        p[s * l + static_cast<int64_t>(k)] = (*encoded[s])[k];
        v[s * l + static_cast<int64_t>(k)] = true;
      }
    }
    t.ids = ids.to(device);
  }
  t.valid = valid.to(device);
  return t;
}

T2lModelImpl::T2lModelImpl(const T2lOptions& o, int64_t latent_dim_)
    : options(o), latent_dim(latent_dim_) {
  const TransformerSizes s = SizesOf(o);
  if (o.text_features == "hashed_bag") {
    bag = register_module("bag",
                          torch::nn::Embedding(o.hash_buckets + 2, o.text_dim));
  }
  text_encoder =
      register_module("text_encoder", FirstTokenEncoder(o.text_dim, s));
  latent_encoder =
      register_module("latent_encoder", FirstTokenEncoder(latent_dim, s));
  latent_decoder =
      register_module("latent_decoder", TimeQueryDecoder(latent_dim, s));
}

torch::Tensor T2lModelImpl::EncodeText(const T2lText& text) {
  if (bag) {
    TORCH_CHECK(text.ids.defined(), "T2lModel: the hashed bag needs ids");
    return text_encoder(bag(text.ids), text.valid);
  }
  TORCH_CHECK(text.features.defined(), "T2lModel: word vectors needed");
  return text_encoder(text.features, text.valid);
}

T2lLosses T2lModelImpl::Loss(const T2lText& text,
                             const torch::Tensor& latents,
                             const torch::Tensor& latent_valid) {
  namespace F = torch::nn::functional;
  const torch::Tensor z_t = EncodeText(text);
  const torch::Tensor z_l = latent_encoder(latents, latent_valid);
  T2lLosses l;
  l.text_path =
      MaskedSmoothL1(latent_decoder(z_t, latent_valid), latents, latent_valid);
  l.latent_path =
      MaskedSmoothL1(latent_decoder(z_l, latent_valid), latents, latent_valid);
  l.similarity = F::smooth_l1_loss(z_t, z_l);
  l.total =
      l.text_path + l.latent_path + options.similarity_weight * l.similarity;
  return l;
}

torch::Tensor T2lModelImpl::Predict(const T2lText& text,
                                    const torch::Tensor& latent_valid) {
  return latent_decoder(EncodeText(text), latent_valid);
}

torch::Tensor PredictLatents(T2lModel& model,
                             const T2lTextBackend& backend,
                             const std::vector<std::string>& words,
                             int64_t num_latents) {
  TORCH_CHECK(num_latents > 0, "PredictLatents: expected J > 0");
  torch::NoGradGuard no_grad;
  const bool was_training = model->is_training();
  model->eval();
  const torch::Device device = model->latent_encoder->token.device();
  const std::vector<int64_t> codes = backend.Encode(words);
  const T2lText text = backend.Batch({&codes}, device);
  const torch::Tensor valid = torch::ones(
      {1, num_latents}, torch::TensorOptions(device).dtype(torch::kBool));
  const torch::Tensor l = model->Predict(text, valid);
  if (was_training) model->train();
  return l[0].to(torch::kCPU);
}

Json T2lModelJson(const T2lModel& model) {
  return {{"latent_dim", model->latent_dim},
          {"options", model->options.ToJson()}};
}

T2lModel LoadT2lModel(const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string json_path = (fs::path(dir) / "model.json").string();
  const std::string pt_path = (fs::path(dir) / "model.pt").string();
  if (!fs::exists(json_path) || !fs::exists(pt_path))
    throw InputError(dir, "t2l", "model.json or model.pt missing");
  const Json j = ReadJson(json_path);
  const Json& o = j.at("options");
  T2lOptions options;
  options.text_features = o.at("text_features").get<std::string>();
  options.text_dim = o.at("text_dim").get<int64_t>();
  options.hash_buckets = o.at("hash_buckets").get<int64_t>();
  options.model_dim = o.at("model_dim").get<int64_t>();
  options.ff_dim = o.at("ff_dim").get<int64_t>();
  options.num_layers = o.at("num_layers").get<int64_t>();
  options.num_heads = o.at("num_heads").get<int64_t>();
  options.dropout = o.at("dropout").get<double>();
  options.similarity_weight = o.at("similarity_weight").get<double>();
  T2lModel model(options, j.at("latent_dim").get<int64_t>());
  torch::load(model, pt_path);
  model->eval();
  return model;
}

}  // namespace comand::torch_stages
