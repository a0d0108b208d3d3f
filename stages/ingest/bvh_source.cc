// A BVH mocap folder (architecture.md §5): every *.bvh and *.bvh.gz under
// ingest.root, labels from sidecar .json files and the nearest cfg/ label
// lists, captions from captions.tsv (or templates built from the labels).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

#include "pipeline/core/file_util.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/mocap/bvh_import.h"
#include "pipeline/core/text/captions.h"
#include "stages/ingest/ingest_source.h"

namespace comand::stages {
namespace {
namespace fs = std::filesystem;

bool IsBvh(const fs::path& p) {
  const std::string s = p.filename().string();
  auto ends = [&](const std::string& suf) {
    return s.size() > suf.size() &&
           s.compare(s.size() - suf.size(), suf.size(), suf) == 0;
  };
  return ends(".bvh") || ends(".bvh.gz");
}

std::string Stem(const fs::path& p) {
  std::string s = p.filename().string();
  for (const char* suf : {".bvh.gz", ".bvh"}) {
    const std::string x = suf;
    if (s.size() > x.size() && s.compare(s.size() - x.size(), x.size(), x) == 0)
      return s.substr(0, s.size() - x.size());
  }
  return s;
}

// Lines of a cfg/*_label.txt with the "dataset-N_" prefix stripped.
std::vector<std::string> ReadLabelList(const fs::path& file) {
  static const std::regex kPrefix(R"(^dataset-[0-9]+_)");
  std::vector<std::string> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' '))
      line.pop_back();
    if (line.empty()) continue;
    out.push_back(std::regex_replace(line, kPrefix, ""));
  }
  return out;
}

std::string JoinTokens(const std::vector<text::Token>& tokens) {
  std::string out;
  for (const text::Token& t : tokens)
    out += (out.empty() ? "" : " ") + t.word + "/" + t.pos;
  return out;
}

// "walk-turn-left" + "tired" -> "a person walk turn left in a tired way".
void TemplateCaption(const std::string& content,
                     const std::string& style,
                     StoredCaption* c) {
  std::vector<std::string> words;
  std::string w;
  for (char ch : content + "-") {
    if (std::isalpha(static_cast<unsigned char>(ch))) {
      w += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    } else if (!w.empty()) {
      words.push_back(w);
      w.clear();
    }
  }
  c->text = "a person";
  c->tokens = "a/DET person/NOUN";
  for (size_t i = 0; i < words.size(); ++i) {
    c->text += " " + words[i];
    c->tokens += " " + words[i] +
                 (i == 0                                        ? "/VERB"
                  : (words[i] == "left" || words[i] == "right") ? "/ADV"
                                                                : "/NOUN");
  }
  if (!style.empty() && style != "normal") {
    c->text += " in a " + style + " way";
    c->tokens += " in/ADP a/DET " + style + "/ADJ way/NOUN";
  }
}

class BvhSource : public IngestSource {
 public:
  explicit BvhSource(const IngestOptions& options)
      : options_(options), root_(options.root) {
    std::error_code ec;
    if (!fs::is_directory(root_, ec))
      throw InputError(options.root, "ingest.root", "not a folder");
    for (auto it = fs::recursive_directory_iterator(root_, ec);
         it != fs::recursive_directory_iterator();
         ++it) {
      if (it->is_regular_file() && IsBvh(it->path()))
        files_.push_back(it->path());
    }
    std::sort(files_.begin(), files_.end());
    if (files_.empty())
      throw InputError(options.root,
                       "ingest.root",
                       "no .bvh or .bvh.gz files under this folder");
    if (options.max_motions > 0 && files_.size() > size_t(options.max_motions))
      files_.resize(options.max_motions);
    for (const fs::path& f : files_) {
      const fs::path cfg = CfgFolder(f);
      if (!cfg.empty() && !label_lists_.count(cfg)) {
        label_lists_[cfg] = {ReadLabelList(cfg / "content_label.txt"),
                             ReadLabelList(cfg / "style_label.txt")};
      }
    }
    const fs::path tsv = root_ / "captions.tsv";
    if (fs::exists(tsv)) captions_ = text::ReadCaptionsTsv(tsv.string());
  }

  int64_t NumItems() const override {
    return static_cast<int64_t>(files_.size());
  }
  std::string ItemName(int64_t i) const override { return files_[i].string(); }

  LoadedItem Load(int64_t i) const override {
    const fs::path& file = files_[i];
    const std::string source = file.string();
    LoadedItem item;
    LoadedMotion base;
    ReadLabels(file, &base);
    const std::string rel = fs::relative(file, root_).generic_string();
    const auto row = captions_.find(rel);
    std::vector<StoredCaption> captions;
    if (row != captions_.end()) {
      for (const text::Caption& c : row->second.captions)
        captions.push_back({c.text, JoinTokens(c.tokens), 0, 0});
      base.verb = row->second.verb;
    } else if (!base.content.empty()) {
      StoredCaption c;
      TemplateCaption(base.content, base.style, &c);
      captions.push_back(c);
      item.captions_generated = 1;
    }
    const RowMatrixXd raw =
        mocap::LoadBvhAsHumanMl3dJoints(source, options_.bvh);
    if (raw.rows() - 1 < options_.min_frames) {
      throw SkipError("too_short",
                      source,
                      "too short: " + std::to_string(raw.rows() - 1) +
                          " feature frames at 20 fps, need " +
                          std::to_string(options_.min_frames));
    }
    if (raw.rows() - 1 > options_.max_frames && !options_.split_long) {
      throw SkipError("too_long",
                      source,
                      "too long: " + std::to_string(raw.rows() - 1) +
                          " feature frames, limit " +
                          std::to_string(options_.max_frames) +
                          " (ingest.split_long is off)");
    }
    const std::vector<RowMatrixXd> pieces =
        SegmentRawJoints(raw, options_.min_frames, options_.max_frames);
    std::vector<LoadedMotion> originals;
    for (size_t k = 0; k < pieces.size(); ++k) {
      LoadedMotion m = base;
      const std::string name = pieces.size() == 1
                                   ? Stem(file)
                                   : Stem(file) + "@" + std::to_string(k);
      m.record = MakeRecord(name, source, pieces[k], options_.foot_threshold);
      m.record.captions = captions;
      originals.push_back(m);
    }
    item.motions = originals;
    if (options_.mirror) {
      for (size_t k = 0; k < pieces.size(); ++k) {
        item.motions.push_back(
            MirrorMotion(originals[k], pieces[k], options_.foot_threshold));
      }
    }
    return item;
  }

 private:
  // Sidecar labels, named through the nearest cfg/ folder above the clip.
  void ReadLabels(const fs::path& file, LoadedMotion* m) const {
    const fs::path sidecar = file.parent_path() / (Stem(file) + ".json");
    if (!fs::exists(sidecar)) return;
    const Json j = ReadJson(sidecar.string());
    auto index = [&](const char* key) -> int {
      if (!j.contains(key)) return -1;
      if (!j[key].is_number_integer() || j[key].get<int>() < 0) {
        throw InputError(sidecar.string(),
                         key,
                         "expected a non-negative integer label index");
      }
      return j[key].get<int>();
    };
    const int content = index("content"), style = index("style");
    const fs::path cfg = CfgFolder(file);
    const auto lists = label_lists_.find(cfg);
    auto name = [&](int idx, const char* list, bool first) -> std::string {
      if (idx < 0) return "";
      if (lists != label_lists_.end()) {
        const std::vector<std::string>& names =
            first ? lists->second.first : lists->second.second;
        if (names.empty()) return std::to_string(idx);
        if (idx >= static_cast<int>(names.size())) {
          throw InputError(sidecar.string(),
                           list,
                           "label index " + std::to_string(idx) +
                               " is beyond the " +
                               std::to_string(names.size()) + " names of " +
                               (cfg / list).string());
        }
        return names[idx];
      }
      return std::to_string(idx);
    };
    m->content = name(content, "content_label.txt", true);
    m->style = name(style, "style_label.txt", false);
  }

  // The cfg/ folder of the nearest folder above `file` (up to the root), or "".
  fs::path CfgFolder(const fs::path& file) const {
    for (fs::path dir = file.parent_path();; dir = dir.parent_path()) {
      if (fs::is_directory(dir / "cfg")) return dir / "cfg";
      if (dir == root_ || dir == dir.parent_path() ||
          dir.string().size() <= root_.string().size())
        return "";
    }
  }

  IngestOptions options_;
  fs::path root_;
  std::vector<fs::path> files_;
  std::map<std::string, text::CaptionRow> captions_;
  // cfg folder -> (content names, style names), read once.
  std::map<fs::path,
           std::pair<std::vector<std::string>, std::vector<std::string>>>
      label_lists_;
};

}  // namespace

std::unique_ptr<IngestSource> MakeBvhSource(const IngestOptions& options) {
  return std::make_unique<BvhSource>(options);
}

}  // namespace comand::stages
