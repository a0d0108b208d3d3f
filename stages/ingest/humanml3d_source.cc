// A HumanML3D folder (humanml3d-format.md §10–12): the split files name the
// motions; features from new_joint_vecs/, joints from new_joints/ (or
// recovered from the features), captions from texts/. The loader rules of
// §12 apply: a motion is kept only when min_frames <= T' <= max_frames
// (40 <= T' < 200); a caption with a time range becomes its own sample,
// cropped to [int(start*20), int(end*20)), when its length passes the same
// test; the whole motion is a sample only if some caption covers it whole.

#include <filesystem>
#include <fstream>

#include "pipeline/core/motion/recover.h"
#include "pipeline/core/motion/stats.h"
#include "pipeline/core/npy_io.h"
#include "pipeline/core/text/captions.h"
#include "stages/ingest/ingest_source.h"

namespace comand::stages {
namespace {
namespace fs = std::filesystem;

struct Entry {
  std::string name;
  Split split;
};

std::string JoinTokens(const std::vector<text::Token>& tokens) {
  std::string out;
  for (const text::Token& t : tokens)
    out += (out.empty() ? "" : " ") + t.word + "/" + t.pos;
  return out;
}

class HumanMl3dSource : public IngestSource {
 public:
  explicit HumanMl3dSource(const IngestOptions& options)
      : options_(options), root_(options.root) {
    std::error_code ec;
    if (!fs::is_directory(root_, ec))
      throw InputError(options.root, "ingest.root", "not a folder");
    const std::pair<const char*, Split> files[] = {{"train.txt", Split::kTrain},
                                                   {"val.txt", Split::kVal},
                                                   {"test.txt", Split::kTest}};
    for (const auto& [file, split] : files) {
      const fs::path path = root_ / file;
      std::ifstream in(path);
      if (!in)
        throw InputError(
            path.string(),
            "",
            "split file missing (HumanML3D folders hold train/val/test.txt)");
      int taken = 0;
      for (std::string line; std::getline(in, line);) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' '))
          line.pop_back();
        if (line.empty()) continue;
        if (!options.mirror && line[0] == 'M') continue;
        if (options.max_motions > 0 && taken >= options.max_motions) break;
        entries_.push_back({line, split});
        ++taken;
      }
    }
  }

  int64_t NumItems() const override {
    return static_cast<int64_t>(entries_.size());
  }
  std::string ItemName(int64_t i) const override {
    return (root_ / "new_joint_vecs" / (entries_[i].name + ".npy")).string();
  }

  bool StatsFromData(Eigen::VectorXf* mean,
                     Eigen::VectorXf* std) const override {
    if (!fs::exists(root_ / "Mean.npy") || !fs::exists(root_ / "Std.npy"))
      return false;
    const motion::MeanStd s = motion::LoadMeanStd(root_.string());
    *mean = s.mean;
    *std = s.std;
    return true;
  }

  LoadedItem Load(int64_t i) const override {
    const Entry& e = entries_[i];
    const std::string vec_path = ItemName(i);
    std::vector<int64_t> shape;
    std::vector<float> v = ReadNpyAsFloat(vec_path, {-1, 263}, false, &shape);
    const Eigen::Map<RowMatrixXf> features(v.data(), shape[0], 263);
    if (!features.allFinite())
      throw SkipError("nan", vec_path, "features contain NaN or inf");
    CheckLength(vec_path, features.rows());
    RowMatrixXf joints;
    const fs::path joints_path = root_ / "new_joints" / (e.name + ".npy");
    if (fs::exists(joints_path)) {
      std::vector<float> j = ReadNpyAsFloat(
          joints_path.string(), {shape[0], 22, 3}, true, nullptr);
      joints = Eigen::Map<RowMatrixXf>(j.data(), shape[0], 66);
    } else {
      joints = motion::RecoverFromRic(features, vec_path);
    }
    const fs::path text_path = root_ / "texts" / (e.name + ".txt");
    if (!fs::exists(text_path))
      throw SkipError(
          "no_captions", text_path.string(), "caption file missing");
    std::vector<std::string> errors;
    const std::vector<text::Caption> captions =
        text::ReadCaptionFile(text_path.string(), &errors);

    LoadedItem item;
    item.notes = errors;
    LoadedMotion whole;
    whole.record.name = e.name;
    whole.record.source = vec_path;
    whole.record.split = e.split;
    whole.record.mirrored = e.name[0] == 'M';
    whole.has_split = true;
    int sub = 0;
    for (const text::Caption& c : captions) {
      const StoredCaption stored{c.text,
                                 JoinTokens(c.tokens),
                                 static_cast<float>(c.start),
                                 static_cast<float>(c.end)};
      if (c.start == 0 && c.end == 0) {
        whole.record.captions.push_back({stored.text, stored.tokens, 0, 0});
        continue;
      }
      const auto [f0, f1] = text::FrameRange(c);
      const int64_t b = std::max<int64_t>(0, f0),
                    en = std::min<int64_t>(features.rows(), f1);
      if (en - b < options_.min_frames || en - b > options_.max_frames) {
        item.dropped.push_back("sub-caption " + std::to_string(f0) + "-" +
                               std::to_string(f1) + " of " + e.name +
                               ": length " + std::to_string(en - b));
        continue;
      }
      LoadedMotion crop;
      crop.record.name = std::string(1, static_cast<char>('A' + sub % 23)) +
                         "_" + e.name +
                         (sub >= 23 ? std::to_string(sub / 23) : "");
      ++sub;
      crop.record.source = vec_path;
      crop.record.split = e.split;
      crop.record.mirrored = whole.record.mirrored;
      crop.has_split = true;
      crop.record.features = features.middleRows(b, en - b);
      crop.record.joints = joints.middleRows(b, en - b);
      crop.record.captions.push_back(stored);
      item.motions.push_back(crop);
    }
    if (!whole.record.captions.empty()) {
      whole.record.features = features;
      whole.record.joints = joints;
      item.motions.insert(item.motions.begin(), whole);
    }
    if (item.motions.empty())
      throw SkipError("no_captions", text_path.string(), "no usable caption");
    return item;
  }

 private:
  void CheckLength(const std::string& source, int64_t rows) const {
    if (rows < options_.min_frames) {
      throw SkipError("too_short",
                      source,
                      "too short: " + std::to_string(rows) + " frames, need " +
                          std::to_string(options_.min_frames));
    }
    if (rows > options_.max_frames) {
      throw SkipError("too_long",
                      source,
                      "too long: " + std::to_string(rows) + " frames, limit " +
                          std::to_string(options_.max_frames));
    }
  }

  IngestOptions options_;
  fs::path root_;
  std::vector<Entry> entries_;
};

}  // namespace

std::unique_ptr<IngestSource> MakeHumanMl3dSource(
    const IngestOptions& options) {
  return std::make_unique<HumanMl3dSource>(options);
}

}  // namespace comand::stages
