#include "pipeline/core/text/pos.h"

#include <algorithm>
#include <array>
#include <sstream>
#include <unordered_map>

#include <glog/logging.h>

#include "pipeline/core/text/word_vectors.h"

namespace comand::text {
namespace {

// The word lists of evaluation.md §2.4, verbatim, in their checking order
// ('dance' is listed twice in the original Act_VIP list; once is enough).
const std::unordered_map<std::string, PosClass>& VipWords() {
  static const std::unordered_map<std::string, PosClass> table = [] {
    const std::vector<std::pair<PosClass, const char*>> lists = {
        {PosClass::kLocVip,
         "left right clockwise counterclockwise anticlockwise forward back "
         "backward up down straight curve"},
        {PosClass::kBodyVip,
         "arm chin foot feet face hand mouth leg waist eye knee shoulder "
         "thigh"},
        {PosClass::kObjVip,
         "stair dumbbell chair window floor car ball handrail baseball "
         "basketball"},
        {PosClass::kActVip,
         "walk run swing pick bring kick put squat throw hop dance jump turn "
         "stumble stop sit lift lower raise wash stand kneel stroll rub bend "
         "balance flap jog shuffle lean rotate spin spread climb"},
        {PosClass::kDescVip,
         "slowly carefully fast careful slow quickly happy angry sad happily "
         "angrily sadly"},
    };
    std::unordered_map<std::string, PosClass> t;
    // emplace keeps the first list's class, like checking the lists in order.
    for (const auto& [pos_class, words] : lists) {
      std::istringstream in(words);
      std::string word;
      while (in >> word) t.emplace(word, pos_class);
    }
    return t;
  }();
  return table;
}

const std::unordered_map<std::string, PosClass>& TagClasses() {
  static const std::unordered_map<std::string, PosClass> table = {
      {"VERB", PosClass::kVerb},
      {"NOUN", PosClass::kNoun},
      {"DET", PosClass::kDet},
      {"ADP", PosClass::kAdp},
      {"NUM", PosClass::kNum},
      {"AUX", PosClass::kAux},
      {"PRON", PosClass::kPron},
      {"ADJ", PosClass::kAdj},
      {"ADV", PosClass::kAdv},
  };
  return table;
}

constexpr std::array<const char*, kNumPosClasses> kClassNames = {"VERB",
                                                                 "NOUN",
                                                                 "DET",
                                                                 "ADP",
                                                                 "NUM",
                                                                 "AUX",
                                                                 "PRON",
                                                                 "ADJ",
                                                                 "ADV",
                                                                 "Loc_VIP",
                                                                 "Body_VIP",
                                                                 "Obj_VIP",
                                                                 "Act_VIP",
                                                                 "Desc_VIP",
                                                                 "OTHER"};

}  // namespace

int PosIndex(const Token& token) {
  const auto& vip = VipWords();
  const auto word = vip.find(token.word);
  if (word != vip.end()) return static_cast<int>(word->second);
  const auto& tags = TagClasses();
  const auto tag = tags.find(token.pos);
  return static_cast<int>(tag != tags.end() ? tag->second : PosClass::kOther);
}

const char* PosClassName(int index) {
  CHECK(index >= 0 && index < kNumPosClasses) << "POS class index " << index;
  return kClassNames[index];
}

EvaluatorTokens MakeEvaluatorTokens(const std::vector<Token>& tokens,
                                    const WordVectors* vocabulary,
                                    int max_text_len) {
  CHECK_GE(max_text_len, 0);
  constexpr int kOther = static_cast<int>(PosClass::kOther);
  EvaluatorTokens out;
  out.words.push_back("sos");
  out.pos.push_back(kOther);
  const size_t n = std::min(tokens.size(), static_cast<size_t>(max_text_len));
  for (size_t i = 0; i < n; ++i) {
    const Token& token = tokens[i];
    const bool known =
        vocabulary == nullptr || vocabulary->Contains(token.word);
    out.words.push_back(token.word);
    out.pos.push_back(known ? PosIndex(token) : kOther);
  }
  out.words.push_back("eos");
  out.pos.push_back(kOther);
  out.length = static_cast<int>(out.words.size());
  while (static_cast<int>(out.words.size()) < max_text_len + 2) {
    out.words.push_back("unk");
    out.pos.push_back(kOther);
  }
  return out;
}

}  // namespace comand::text
