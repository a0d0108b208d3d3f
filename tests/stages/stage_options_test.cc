// The option schemas of every stage (pipeline/core/options.h): the params
// JSON is byte-identical to the hand-written ToJson() it replaced (a changed
// byte re-runs every cached stage), each field list names every member of
// its struct, and the rules keep their messages.

#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ik/ik_options.h"
#include "pipeline/core/error.h"
#include "pipeline/core/mocap/bvh_import.h"
#include "pipeline/core/options.h"
#include "pipeline/core/synth/synth.h"
#include "stages/clusters/clusters_options.h"
#include "stages/evaluate/evaluate_options.h"
#include "stages/evaluator/evaluator_options.h"
#include "stages/generate/generate_options.h"
#include "stages/ingest/ingest_options.h"
#include "stages/kmeans/kmeans.h"
#include "stages/l2m/l2m_options.h"
#include "stages/matching/match_options.h"
#include "stages/pae/pae_options.h"
#include "stages/report/report_options.h"
#include "stages/t2l/t2l_options.h"
#include "stages/windows/windows_options.h"

namespace comand {
namespace {

// Every key set to a value other than its default.
constexpr char kCustom[] = R"(seed: 3
ingest:
  source: bvh
  root: data/bvh
  mirror: true
  min_frames: 30
  max_frames: 150
  split_long: false
  max_motions: 7
  max_skipped_fraction: 0.25
  foot_threshold: 0.003
  split_fractions: [0.7, 0.2, 0.1]
  bvh:
    mapping: humanml3d
    mapping_spec: []
    scale: 0.5
  synthetic:
    num_motions: 12
    min_seconds: 3
    max_seconds: 5.5
    actions: [walk, run]
    random_placement: false
windows:
  train_stride: 3
pae:
  hidden_channels: 12
  latent_channels: 5
  window_length: 31
  batch_size: 16
  epochs: 4
  steps: 100
  lr: 0.002
  lr_min: 0.00001
  weight_decay: 0.5
clusters:
  k: 7
  n_init: 2
  max_iter: 50
  tol: 0.001
  features: pca_raw
  subset: all
  ablation: false
  perplexity: 12.5
  tsne_iterations: 250
l2m:
  model_dim: 96
  ff_dim: 200
  num_layers: 3
  num_heads: 6
  dropout: 0.2
  max_frames: 100
  batch_size: 8
  epochs: 5
  steps: 11
  lr: 0.003
  weight_decay: 0.02
  blank_probability: 0.3
  similarity_weight: 0.001
t2l:
  text_features: hashed_bag
  text_dim: 48
  hash_buckets: 512
  model_dim: 96
  ff_dim: 200
  num_layers: 3
  num_heads: 6
  dropout: 0.2
  batch_size: 8
  epochs: 5
  steps: 11
  lr: 0.003
  weight_decay: 0.02
  similarity_weight: 0.001
evaluator:
  text_hidden: 16
  motion_hidden: 24
  movement_hidden: 32
  embedding_size: 8
  batch_size: 4
  epochs: 3
  steps: 9
  lr: 0.01
  margin: 2.5
  clip_norm: 1.5
evaluate:
  replications: 3
  crops_per_item: 2
  batch_size: 64
  multiaction: false
  multiaction_sequences: 10
  multiaction_min_share: 0.75
  classifier_steps: 50
  classifier_hidden: 32
generate:
  flann_trees: 8
  flann_checks: 64
  match_exact: true
  match_k: 3
  multimodality: false
  mm_num_samples: 10
  mm_num_repeats: 5
ik:
  method: analytic
  position_weight: 2.0
  rotation_smoothness_weight: 0.2
  root_smoothness_weight: 0.5
  twist_weight: 3.0
  loss: huber
  loss_scale: 0.05
  max_iterations: 20
  function_tolerance: 0.001
  gradient_tolerance: 1.0e-9
  parameter_tolerance: 1.0e-7
  linear_solver: cgnr
  foot_threshold: 0.004
report:
  gates: configs/gates/smoke.yaml
)";

// The params of each stage's options for `config`, as the stage computes
// them.
std::string ParamsOf(const std::string& stage, const Config& c) {
  if (stage == "ingest")
    return stages::ReadIngestOptions(c.Section("ingest")).ToJson().dump();
  if (stage == "windows") return stages::ReadWindowsOptions(c).ToJson().dump();
  if (stage == "pae")
    return stages::ReadPaeOptions(c.Section("pae")).ToJson().dump();
  if (stage == "clusters")
    return clusters::ReadClustersOptions(c.Section("clusters")).ToJson().dump();
  if (stage == "l2m")
    return stages::ReadL2mOptions(c.Section("l2m")).ToJson().dump();
  if (stage == "t2l")
    return stages::ReadT2lOptions(c.Section("t2l")).ToJson().dump();
  if (stage == "evaluator") {
    return eval_torch::ReadEvaluatorOptions(c.Section("evaluator"))
        .ToJson()
        .dump();
  }
  if (stage == "evaluate")
    return evaluate::ReadEvaluateOptions(c.Section("evaluate")).ToJson().dump();
  if (stage == "generate")
    return generate::ReadGenerateOptions(c.Section("generate")).ToJson().dump();
  if (stage == "ik") return ik::ReadIkOptions(c.Section("ik")).ToJson().dump();
  ADD_FAILURE() << "no stage " << stage;
  return "";
}

struct Golden {
  const char* stage;
  const char* defaults;  // an empty config
  const char* custom;    // kCustom
  const char* custom2;   // kCustom with kCustom2Sets
  const char* smoke;     // configs/smoke.yaml
};

// The params JSON of the hand-written ToJson() before the option schemas
// (commit 015b033), dumped for each config.
const Golden
    kGolden[] =
        {
            {"ingest",
             R"({"bvh":{"mapping":"bandai","mapping_spec":[],"scale":0.01},"foot_threshold":0.002,"max_frames":199,"max_motions":0,"max_skipped_fraction":0.5,"min_frames":40,"mirror":false,"root":"","source":"synthetic","split_fractions":[0.8,0.1,0.1],"split_long":true,"synthetic":{"actions":[],"max_seconds":10.0,"min_seconds":2.0,"num_motions":120,"random_placement":true}})",
             R"({"bvh":{"mapping":"humanml3d","mapping_spec":[],"scale":0.5},"foot_threshold":0.003,"max_frames":150,"max_motions":7,"max_skipped_fraction":0.25,"min_frames":30,"mirror":true,"root":"data/bvh","source":"bvh","split_fractions":[0.7,0.2,0.1],"split_long":false,"synthetic":{"actions":["walk","run"],"max_seconds":5.5,"min_seconds":3.0,"num_motions":12,"random_placement":false}})",
             R"({"bvh":{"mapping":"humanml3d","mapping_spec":[],"scale":0.5},"foot_threshold":0.003,"max_frames":150,"max_motions":7,"max_skipped_fraction":0.25,"min_frames":30,"mirror":true,"root":"","source":"synthetic","split_fractions":[0.7,0.2,0.1],"split_long":false,"synthetic":{"actions":["walk","run"],"max_seconds":5.5,"min_seconds":3.0,"num_motions":12,"random_placement":false}})",
             R"({"bvh":{"mapping":"bandai","mapping_spec":[],"scale":0.01},"foot_threshold":0.002,"max_frames":199,"max_motions":0,"max_skipped_fraction":0.5,"min_frames":40,"mirror":false,"root":"","source":"synthetic","split_fractions":[0.8,0.1,0.1],"split_long":true,"synthetic":{"actions":[],"max_seconds":6.0,"min_seconds":2.0,"num_motions":160,"random_placement":true}})"},
            {"windows",
             R"({"train_stride":1,"window_length":41})",
             R"({"train_stride":3,"window_length":31})",
             R"({"train_stride":3,"window_length":31})",
             R"({"train_stride":5,"window_length":41})"},
            {"pae",
             R"({"batch_size":32,"epochs":10,"hidden_channels":22,"input":"position","latent_channels":8,"lr":0.0001,"lr_min":1e-07,"seed":0,"steps":0,"weight_decay":0.0001,"window_length":41,"window_seconds":2.0})",
             R"({"batch_size":16,"epochs":4,"hidden_channels":12,"input":"position","latent_channels":5,"lr":0.002,"lr_min":1e-05,"seed":0,"steps":100,"weight_decay":0.5,"window_length":31,"window_seconds":1.5})",
             R"({"batch_size":16,"epochs":4,"hidden_channels":12,"input":"position","latent_channels":5,"lr":0.002,"lr_min":1e-05,"seed":0,"steps":100,"weight_decay":0.5,"window_length":31,"window_seconds":1.5})",
             R"({"batch_size":32,"epochs":10,"hidden_channels":8,"input":"position","latent_channels":4,"lr":0.001,"lr_min":1e-07,"seed":0,"steps":300,"weight_decay":0.0001,"window_length":41,"window_seconds":2.0})"},
            {"clusters", R"({"ablation":true,"features":"afb","k":30,"max_iter":300,"n_init":10,"perplexity":30.0,"subset":"auto","tol":0.0001,"tsne_iterations":1000})", R"({"ablation":false,"features":"pca_raw","k":7,"max_iter":50,"n_init":2,"perplexity":12.5,"subset":"all","tol":0.001,"tsne_iterations":250})", R"({"ablation":false,"features":"pca_raw","k":7,"max_iter":50,"n_init":2,"perplexity":12.5,"subset":"all","tol":0.001,"tsne_iterations":250})", R"({"ablation":true,"features":"afb","k":12,"max_iter":300,"n_init":4,"perplexity":30.0,"subset":"auto","tol":0.0001,"tsne_iterations":400})"},
            {"l2m",
             R"({"batch_size":32,"blank_probability":0.2,"dropout":0.1,"epochs":300,"ff_dim":1024,"lr":0.0001,"max_frames":196,"model_dim":256,"num_heads":4,"num_layers":6,"similarity_weight":1e-05,"steps":0,"weight_decay":0.01})",
             R"({"batch_size":8,"blank_probability":0.3,"dropout":0.2,"epochs":5,"ff_dim":200,"lr":0.003,"max_frames":100,"model_dim":96,"num_heads":6,"num_layers":3,"similarity_weight":0.001,"steps":11,"weight_decay":0.02})",
             R"({"batch_size":8,"blank_probability":0.3,"dropout":0.2,"epochs":5,"ff_dim":200,"lr":0.003,"max_frames":100,"model_dim":96,"num_heads":6,"num_layers":3,"similarity_weight":0.001,"steps":11,"weight_decay":0.02})",
             R"({"batch_size":16,"blank_probability":0.2,"dropout":0.1,"epochs":300,"ff_dim":128,"lr":0.001,"max_frames":60,"model_dim":64,"num_heads":4,"num_layers":2,"similarity_weight":1e-05,"steps":200,"weight_decay":0.01})"},
            {"t2l",
             R"({"batch_size":32,"dropout":0.1,"epochs":300,"ff_dim":1024,"hash_buckets":4096,"lr":0.0001,"model_dim":256,"num_heads":4,"num_layers":6,"similarity_weight":1e-05,"steps":0,"text_dim":100,"text_features":"word_vectors","weight_decay":0.01})",
             R"({"batch_size":8,"dropout":0.2,"epochs":5,"ff_dim":200,"hash_buckets":512,"lr":0.003,"model_dim":96,"num_heads":6,"num_layers":3,"similarity_weight":0.001,"steps":11,"text_dim":48,"text_features":"hashed_bag","weight_decay":0.02})",
             R"({"batch_size":8,"dropout":0.2,"epochs":5,"ff_dim":200,"hash_buckets":512,"lr":0.003,"model_dim":96,"num_heads":6,"num_layers":3,"similarity_weight":0.001,"steps":11,"text_dim":100,"text_features":"word_vectors","weight_decay":0.02})",
             R"({"batch_size":16,"dropout":0.1,"epochs":300,"ff_dim":128,"hash_buckets":4096,"lr":0.001,"model_dim":64,"num_heads":4,"num_layers":2,"similarity_weight":1e-05,"steps":300,"text_dim":100,"text_features":"word_vectors","weight_decay":0.01})"},
            {"evaluator",
             R"({"batch_size":32,"clip_norm":0.5,"embedding_size":512,"epochs":300,"lr":0.0001,"margin":10.0,"motion_hidden":1024,"movement_hidden":512,"steps":0,"text_hidden":512})",
             R"({"batch_size":4,"clip_norm":1.5,"embedding_size":8,"epochs":3,"lr":0.01,"margin":2.5,"motion_hidden":24,"movement_hidden":32,"steps":9,"text_hidden":16})",
             R"({"weights":"w.pt"})",
             R"({"batch_size":32,"clip_norm":0.5,"embedding_size":32,"epochs":300,"lr":0.001,"margin":10.0,"motion_hidden":64,"movement_hidden":64,"steps":300,"text_hidden":64})"},
            {"evaluate",
             R"({"crops_per_item":1,"multiaction":{"classifier_hidden":128,"classifier_steps":600,"enabled":true,"min_share":0.5,"sequences":100},"replications":20})",
             R"({"crops_per_item":2,"multiaction":{"classifier_hidden":32,"classifier_steps":50,"enabled":false,"min_share":0.75,"sequences":10},"replications":3})",
             R"({"crops_per_item":2,"multiaction":{"classifier_hidden":32,"classifier_steps":50,"enabled":false,"min_share":0.75,"sequences":10},"replications":3})",
             R"({"crops_per_item":8,"multiaction":{"classifier_hidden":64,"classifier_steps":300,"enabled":true,"min_share":0.5,"sequences":100},"replications":20})"},
            {"generate",
             R"({"flann_checks":1024,"flann_trees":4,"match_exact":false,"match_k":5,"mm_num_repeats":30,"mm_num_samples":100,"multimodality":true})",
             R"({"flann_checks":64,"flann_trees":8,"match_exact":true,"match_k":3,"mm_num_repeats":5,"mm_num_samples":10,"multimodality":false})",
             R"({"flann_checks":64,"flann_trees":8,"match_exact":true,"match_k":3,"mm_num_repeats":5,"mm_num_samples":10,"multimodality":false})",
             R"({"flann_checks":1024,"flann_trees":4,"match_exact":true,"match_k":5,"mm_num_repeats":30,"mm_num_samples":100,"multimodality":true})"},
            {"ik", R"({"foot_threshold":0.002,"function_tolerance":0.0001,"gradient_tolerance":1e-10,"linear_solver":"sparse_normal_cholesky","loss":"none","loss_scale":0.03,"max_iterations":10,"method":"ceres","parameter_tolerance":1e-08,"position_weight":1.0,"root_smoothness_weight":1.0,"rotation_smoothness_weight":0.1,"twist_weight":1.0})", R"({"foot_threshold":0.004,"function_tolerance":0.001,"gradient_tolerance":1e-09,"linear_solver":"cgnr","loss":"huber","loss_scale":0.05,"max_iterations":20,"method":"analytic","parameter_tolerance":1e-07,"position_weight":2.0,"root_smoothness_weight":0.5,"rotation_smoothness_weight":0.2,"twist_weight":3.0})", R"({"foot_threshold":0.004,"function_tolerance":0.001,"gradient_tolerance":1e-09,"linear_solver":"cgnr","loss":"huber","loss_scale":0.05,"max_iterations":20,"method":"analytic","parameter_tolerance":1e-07,"position_weight":2.0,"root_smoothness_weight":0.5,"rotation_smoothness_weight":0.2,"twist_weight":3.0})", R"({"foot_threshold":0.002,"function_tolerance":0.0001,"gradient_tolerance":1e-10,"linear_solver":"sparse_normal_cholesky","loss":"none","loss_scale":0.03,"max_iterations":10,"method":"analytic","parameter_tolerance":1e-08,"position_weight":1.0,"root_smoothness_weight":1.0,"rotation_smoothness_weight":0.1,"twist_weight":1.0})"},
};

const std::vector<std::string> kCustom2Sets = {
    "evaluator.weights=w.pt",
    "ingest.source=synthetic",
    "t2l.text_features=word_vectors"};

TEST(StageOptions, ParamsJsonIsByteIdenticalToTheHandWrittenOne) {
  const Config defaults = Config::FromString("x.yaml", "{}");
  const Config custom = Config::FromString("custom.yaml", kCustom);
  const Config custom2 =
      Config::FromString("custom.yaml", kCustom, kCustom2Sets);
  const Config smoke =
      Config::Load(std::string(COMAND_SOURCE_DIR) + "/configs/smoke.yaml");
  for (const Golden& g : kGolden) {
    SCOPED_TRACE(g.stage);
    EXPECT_EQ(ParamsOf(g.stage, defaults), g.defaults);
    EXPECT_EQ(ParamsOf(g.stage, custom), g.custom);
    EXPECT_EQ(ParamsOf(g.stage, custom2), g.custom2);
    EXPECT_EQ(ParamsOf(g.stage, smoke), g.smoke);
  }
}

// The clusters keys added after the golden params enter the params only
// when set away from their defaults (so the paper's configs keep their
// hashes), and then change them.
TEST(StageOptions, NewClustersKeysEnterTheParamsWhenSet) {
  const std::string defaults =
      ParamsOf("clusters", Config::FromString("x.yaml", "{}"));
  const std::vector<std::pair<std::string, std::string>> sets = {
      {"clusters.frequency=log", R"("frequency":"log")"},
      {"clusters.fit=train", R"("fit":"train")"},
      {"clusters.score=test", R"("score":"test")"},
      {"clusters.seed=9", R"("seed":9)"},
      {"clusters.outliers=sigma", R"("outlier_sigma":3.0,"outliers":"sigma")"}};
  for (const auto& [set, entry] : sets) {
    const std::string p =
        ParamsOf("clusters", Config::FromString("x.yaml", "{}", {set}));
    EXPECT_NE(p, defaults) << set;
    EXPECT_NE(p.find(entry), std::string::npos) << set << ": " << p;
  }
  // outlier_sigma alone changes nothing without outliers: sigma.
  EXPECT_EQ(ParamsOf("clusters",
                     Config::FromString(
                         "x.yaml", "{}", {"clusters.outlier_sigma=2"})),
            defaults);
}

// A new member missing from its struct's field list fails here.
TEST(StageOptions, EachFieldListNamesEveryMember) {
  EXPECT_EQ(stages::IngestOptionFields().NumMembers(),
            AggregateArity<stages::IngestOptions>());
  EXPECT_EQ(synth::SynthOptionFields().NumMembers(),
            AggregateArity<synth::SynthOptions>());
  EXPECT_EQ(mocap::BvhImportOptionFields().NumMembers(),
            AggregateArity<mocap::BvhImportOptions>());
  EXPECT_EQ(stages::WindowsOptionFields().NumMembers(),
            AggregateArity<stages::WindowsOptions>());
  EXPECT_EQ(stages::PaeOptionFields().NumMembers(),
            AggregateArity<stages::PaeOptions>());
  EXPECT_EQ(clusters::KMeansOptionFields().NumMembers(),
            AggregateArity<clusters::KMeansOptions>());
  EXPECT_EQ(clusters::ClustersOptionFields().NumMembers(),
            AggregateArity<clusters::ClustersOptions>());
  EXPECT_EQ(stages::L2mOptionFields().NumMembers(),
            AggregateArity<stages::L2mOptions>());
  EXPECT_EQ(stages::T2lOptionFields().NumMembers(),
            AggregateArity<stages::T2lOptions>());
  EXPECT_EQ(eval_torch::EvaluatorOptionFields().NumMembers(),
            AggregateArity<eval_torch::EvaluatorOptions>());
  EXPECT_EQ(evaluate::MultiActionOptionFields().NumMembers(),
            AggregateArity<evaluate::MultiActionOptions>());
  EXPECT_EQ(evaluate::EvaluateOptionFields().NumMembers(),
            AggregateArity<evaluate::EvaluateOptions>());
  EXPECT_EQ(matching::MatchOptionFields().NumMembers(),
            AggregateArity<matching::MatchOptions>());
  EXPECT_EQ(generate::GenerateOptionFields().NumMembers(),
            AggregateArity<generate::GenerateOptions>());
  EXPECT_EQ(ik::IkOptionFields().NumMembers(), AggregateArity<ik::IkOptions>());
  EXPECT_EQ(report::ReportOptionFields().NumMembers(),
            AggregateArity<report::ReportOptions>());
  // The arity itself: 12 members of ingest (bvh and synthetic one each).
  EXPECT_EQ(AggregateArity<stages::IngestOptions>(), 12u);
  EXPECT_EQ(AggregateArity<stages::PaeOptions>(), 13u);
}

// The error of reading `yaml` through `read`, "" when none.
std::string ErrorOf(const std::string& yaml,
                    const std::function<void(const Config&)>& read) {
  try {
    read(Config::FromString("x.yaml", yaml));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StageOptions, RulesKeepTheirMessages) {
  const auto pae = [](const Config& c) {
    stages::ReadPaeOptions(c.Section("pae"));
  };
  EXPECT_EQ(ErrorOf("pae:\n  window_length: 40\n", pae),
            "x.yaml:2: pae.window_length: must be odd (a centred window), got "
            "40");
  EXPECT_EQ(ErrorOf("pae:\n  window_length: 1\n", pae),
            "x.yaml:2: pae.window_length: must be >= 3, got 1");
  EXPECT_EQ(ErrorOf("pae:\n  lr: 0.001\n  lr_min: 0.01\n", pae),
            "x.yaml:3: pae.lr_min: must be <= 0.001, got 0.01");
  EXPECT_EQ(ErrorOf("pae:\n  epochs: 0\n", pae),
            "x.yaml:2: pae.epochs: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("pae:\n  epochs: 0\n  steps: 5\n", pae), "");
  const auto clusters = [](const Config& c) {
    clusters::ReadClustersOptions(c.Section("clusters"));
  };
  EXPECT_EQ(ErrorOf("clusters:\n  k: 0\n", clusters),
            "x.yaml:2: clusters.k: must be > 1, got 0");
  EXPECT_EQ(ErrorOf("clusters:\n  features: raw\n", clusters),
            "x.yaml:2: clusters.features: must be one of afb | afb_speed | "
            "afb_phase | pca_raw | mean_std | mean_std_pca, got 'raw'");
  EXPECT_EQ(ErrorOf("clusters:\n  frequency: ln\n", clusters),
            "x.yaml:2: clusters.frequency: must be one of raw | log, got 'ln'");
  EXPECT_EQ(ErrorOf("clusters:\n  fit: test\n", clusters),
            "x.yaml:2: clusters.fit: must be one of all | train, got 'test'");
  EXPECT_EQ(ErrorOf("clusters:\n  score: train\n", clusters),
            "x.yaml:2: clusters.score: must be one of all | test, got 'train'");
  EXPECT_EQ(ErrorOf("clusters:\n  outliers: 3sigma\n", clusters),
            "x.yaml:2: clusters.outliers: must be one of none | sigma, got "
            "'3sigma'");
  EXPECT_EQ(ErrorOf("clusters:\n  outlier_sigma: 0\n", clusters),
            "x.yaml:2: clusters.outlier_sigma: must be > 0, got 0");
  EXPECT_EQ(ErrorOf("clusters:\n  seed: 5\n  features: mean_std_pca\n"
                    "  frequency: log\n  fit: train\n  score: test\n"
                    "  outliers: sigma\n  outlier_sigma: 2.5\n",
                    clusters),
            "");
  const auto l2m = [](const Config& c) {
    stages::ReadL2mOptions(c.Section("l2m"));
  };
  EXPECT_EQ(ErrorOf("l2m:\n  model_dim: 64\n  num_heads: 5\n", l2m),
            "x.yaml:3: l2m.num_heads: must divide model_dim (64), got 5");
  EXPECT_EQ(ErrorOf("l2m:\n  max_frames: 200\n", l2m),
            "x.yaml:2: l2m.max_frames: must be <= 196, got 200");
  const auto t2l = [](const Config& c) {
    stages::ReadT2lOptions(c.Section("t2l"));
  };
  EXPECT_EQ(ErrorOf("t2l:\n  text_features: bag\n", t2l),
            "x.yaml:2: t2l.text_features: expected word_vectors or hashed_bag, "
            "got 'bag'");
  EXPECT_EQ(ErrorOf("t2l:\n  dropout: 0.95\n", t2l),
            "x.yaml:2: t2l.dropout: must be <= 0.9, got 0.95");
  const auto ingest = [](const Config& c) {
    stages::ReadIngestOptions(c.Section("ingest"));
  };
  EXPECT_EQ(ErrorOf("ingest:\n  source: bvh\n", ingest),
            "x.yaml:2: ingest.root: required for source 'bvh'");
  EXPECT_EQ(ErrorOf("ingest:\n  synthetic:\n    num_motions: 0\n", ingest),
            "x.yaml:3: ingest.synthetic.num_motions: must be > 0, got 0");
  EXPECT_EQ(
      ErrorOf("ingest:\n  synthetic:\n    min_seconds: 5\n    max_seconds: 4\n",
              ingest),
      "x.yaml:4: ingest.synthetic.max_seconds: must be >= 5, got 4");
  EXPECT_EQ(ErrorOf("ingest:\n  bvh:\n    scal: 1\n", ingest),
            "x.yaml:3: ingest.bvh.scal: unknown key (allowed: mapping, "
            "mapping_spec, scale)");
  const auto evaluate = [](const Config& c) {
    evaluate::ReadEvaluateOptions(c.Section("evaluate"));
  };
  EXPECT_EQ(ErrorOf("evaluate:\n  multiaction_min_share: 2\n", evaluate),
            "x.yaml:2: evaluate.multiaction_min_share: must be <= 1, got 2");
  const auto generate = [](const Config& c) {
    generate::ReadGenerateOptions(c.Section("generate"));
  };
  EXPECT_EQ(ErrorOf("generate:\n  flann_trees: 0\n", generate),
            "x.yaml:2: generate.flann_trees: must be >= 1, got 0");
  EXPECT_EQ(ErrorOf("generate:\n  mm_num_repeats: 1\n", generate),
            "x.yaml:2: generate.mm_num_repeats: must be >= 2, got 1");
  EXPECT_EQ(ErrorOf("generate:\n  trees: 3\n", generate),
            "x.yaml:2: generate.trees: unknown key (allowed: flann_trees, "
            "flann_checks, match_exact, match_k, multimodality, "
            "mm_num_samples, mm_num_repeats)");
  const auto evaluator = [](const Config& c) {
    eval_torch::ReadEvaluatorOptions(c.Section("evaluator"));
  };
  EXPECT_EQ(ErrorOf("evaluator:\n  batch_size: 1\n", evaluator),
            "x.yaml:2: evaluator.batch_size: must be > 1, got 1");
  const auto report = [](const Config& c) {
    report::ReadReportOptions(c.Section("report"));
  };
  EXPECT_EQ(ErrorOf("report:\n  gate: a.yaml\n", report),
            "x.yaml:2: report.gate: unknown key (allowed: gates)");
}

TEST(StageOptions, SetGoesThroughTheSchema) {
  const Config c = Config::FromString(
      "x.yaml", "pae:\n  steps: 3\n", {"pae.window_length=31"});
  EXPECT_EQ(stages::ReadPaeOptions(c.Section("pae")).window_seconds, 1.5);
  EXPECT_EQ(stages::ReadWindowsOptions(c).window_length, 31);
  try {
    const Config bad = Config::FromString("x.yaml", "{}", {"clusters.k=0"});
    clusters::ReadClustersOptions(bad.Section("clusters"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--set clusters.k=0: clusters.k: must be > 1, got 0");
  }
}

TEST(StageOptions, DocsListTheKeysOnly) {
  const std::vector<OptionDoc> pae = stages::PaeOptionDocs();
  ASSERT_EQ(pae.size(), 11u);  // not input_channels nor window_seconds
  EXPECT_EQ(pae[0].key, "input");
  EXPECT_EQ(pae[0].default_value, "\"position\"");
  EXPECT_EQ(pae[3].key, "window_length");
  EXPECT_EQ(pae[3].type, "int64");
  EXPECT_EQ(pae[3].default_value, "41");
  EXPECT_EQ(pae[3].range, ">= 3, odd");
  const std::vector<OptionDoc> ingest = stages::IngestOptionDocs();
  EXPECT_EQ(ingest.back().section, "ingest.synthetic");
  EXPECT_EQ(ingest.back().key, "random_placement");
  const std::vector<OptionDoc> generate = generate::GenerateOptionDocs();
  EXPECT_EQ(generate[0].key, "flann_trees");
  EXPECT_EQ(generate[0].section, "generate");
  const std::vector<OptionDoc> clusters = clusters::ClustersOptionDocs();
  EXPECT_EQ(clusters[0].key, "k");  // the embedded k-means keys
  EXPECT_EQ(clusters[0].range, "> 1");
  EXPECT_EQ(stages::WindowsOptionDocs().size(), 1u);  // train_stride
}

}  // namespace
}  // namespace comand
