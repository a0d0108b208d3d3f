#include "stages/generate/generation_cache.h"

#include <glog/logging.h>

#include "pipeline/core/error.h"
#include "pipeline/core/hdf5_io.h"

namespace comand::generate {

int64_t CacheVariant::Find(const CacheKey& key) const {
  if (!indexed_) {
    index_.clear();
    for (size_t i = 0; i < keys.size(); ++i) index_[keys[i]] = int64_t(i);
    indexed_ = true;
  }
  const auto it = index_.find(key);
  return it == index_.end() ? -1 : it->second;
}

const RowMatrixXf& CacheVariant::At(const CacheKey& key,
                                    const std::string& source,
                                    const std::string& variant) const {
  const int64_t i = Find(key);
  if (i < 0)
    throw InputError(
        source,
        variant,
        "no generated motion for caption \"" + key.caption + "\", length " +
            std::to_string(key.length) +
            (key.repeat >= 0 ? ", draw " + std::to_string(key.repeat)
                             : std::string()));
  return rows[i];
}

void CacheVariant::Add(CacheKey key, RowMatrixXf block) {
  keys.push_back(std::move(key));
  rows.push_back(std::move(block));
  indexed_ = false;
}

void WriteGenerationCache(const std::string& path,
                          const GenerationCache& cache) {
  Hdf5Writer w(path);
  w.SetAttribute("/", "width", std::to_string(cache.width));
  for (const auto& [name, v] : cache.variants) {
    CHECK_EQ(v.keys.size(), v.rows.size());
    const std::string g = "/" + name;
    w.CreateGroup(g);
    std::vector<std::string> captions;
    std::vector<int32_t> lengths, repeats;
    std::vector<int64_t> offset = {0};
    for (size_t k = 0; k < v.keys.size(); ++k) {
      CHECK_EQ(v.rows[k].cols(), cache.width);
      captions.push_back(v.keys[k].caption);
      lengths.push_back(v.keys[k].length);
      repeats.push_back(v.keys[k].repeat);
      offset.push_back(offset.back() + v.rows[k].rows());
    }
    RowMatrixXf all(offset.back(), cache.width);
    for (size_t k = 0; k < v.rows.size(); ++k)
      all.middleRows(offset[k], v.rows[k].rows()) = v.rows[k];
    w.WriteStrings(g + "/caption", captions);
    w.WriteVector(g + "/length", lengths);
    w.WriteVector(g + "/repeat", repeats);
    w.WriteVector(g + "/offset", offset);
    w.WriteMatrix(g + "/rows", all);
  }
  w.Commit();
}

GenerationCache ReadGenerationCache(const std::string& path) {
  Hdf5Reader r(path);
  GenerationCache cache;
  const std::string width = r.ReadAttribute("/", "width");
  cache.width = std::stoi(width);
  if (cache.width != 66 && cache.width != 263)
    throw InputError(
        path, "/", "width attribute must be 66 or 263, got " + width);
  for (const std::string& name : r.List("/")) {
    const std::string g = "/" + name;
    const std::vector<std::string> captions = r.ReadStrings(g + "/caption");
    const int64_t k = static_cast<int64_t>(captions.size());
    const std::vector<int32_t> lengths = r.ReadI32(g + "/length", {k});
    const std::vector<int32_t> repeats = r.ReadI32(g + "/repeat", {k});
    const std::vector<int64_t> offset = r.ReadI64(g + "/offset", {k + 1});
    const RowMatrixXf all = r.ReadMatrixF32(g + "/rows", cache.width);
    CacheVariant v;
    for (int64_t i = 0; i < k; ++i) {
      if (offset[i] < 0 || offset[i + 1] < offset[i] ||
          offset[i + 1] > all.rows())
        throw InputError(path,
                         g + "/offset",
                         "offsets are not increasing "
                         "within the rows");
      v.Add({captions[i], lengths[i], repeats[i]},
            all.middleRows(offset[i], offset[i + 1] - offset[i]));
    }
    cache.variants[name] = std::move(v);
  }
  return cache;
}

}  // namespace comand::generate
