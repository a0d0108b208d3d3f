#pragma once
// The fuzz targets of tests/fuzz, one per parser of outside input. Each
// returns whether its parser accepted or rejected `input` (fuzz_target.h);
// the file named in the comment holds it and its input format.

#include <string>

#include "tests/fuzz/fuzz_target.h"

namespace comand::fuzz {

Outcome FuzzNpy(const std::string& input);              // fuzz_npy.cc
Outcome FuzzBvh(const std::string& input);              // fuzz_bvh.cc
Outcome FuzzBvhGzip(const std::string& input);          // fuzz_bvh_gzip.cc
Outcome FuzzCaptions(const std::string& input);         // fuzz_captions.cc
Outcome FuzzCaptionsTsv(const std::string& input);      // fuzz_captions_tsv.cc
Outcome FuzzConfig(const std::string& input);           // fuzz_config.cc
Outcome FuzzWordVectors(const std::string& input);      // fuzz_word_vectors.cc
Outcome FuzzWordVectorsJson(const std::string& input);  // ..._json.cc
Outcome FuzzHdf5Reader(const std::string& input);       // fuzz_hdf5_reader.cc
Outcome FuzzTimeline(const std::string& input);         // fuzz_timeline.cc

}  // namespace comand::fuzz
