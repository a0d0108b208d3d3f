#pragma once
// The text evaluator's token input (evaluation.md §2.4): its 15 POS classes,
// with five word lists that override the tag, and the fixed-length
// [sos, tokens, eos, unk...] sequence it consumes.

#include <string>
#include <vector>

#include "pipeline/core/text/captions.h"

namespace comand::text {

class WordVectors;

// The 15 one-hot positions, in the evaluator's order.
enum class PosClass {
  kVerb = 0,
  kNoun = 1,
  kDet = 2,
  kAdp = 3,
  kNum = 4,
  kAux = 5,
  kPron = 6,
  kAdj = 7,
  kAdv = 8,
  kLocVip = 9,
  kBodyVip = 10,
  kObjVip = 11,
  kActVip = 12,
  kDescVip = 13,
  kOther = 14,
};
constexpr int kNumPosClasses = 15;

// The POS one-hot index (0..14) of a token: a word in one of the lists
// Loc_VIP, Body_VIP, Obj_VIP, Act_VIP, Desc_VIP (checked in that order)
// gets that class; otherwise the tag VERB, NOUN, DET, ADP, NUM, AUX, PRON,
// ADJ or ADV gets its class, and any other tag (CCONJ, PART, "OTHER", ...)
// gets OTHER (14). Words and tags are compared exactly, as the original
// evaluator does (the data is lower-case words, upper-case tags).
int PosIndex(const Token& token);

// The class names as the evaluator spells them: "VERB", ..., "Loc_VIP", ...,
// "OTHER". `index` in 0..14.
const char* PosClassName(int index);

// The evaluator's fixed-length token sequence of one caption.
struct EvaluatorTokens {
  std::vector<std::string>
      words;  // [max_text_len + 2] the caption's words, "sos", "eos", "unk"
  std::vector<int> pos;  // [max_text_len + 2] PosIndex of each position
  int length = 0;        // sent_len: real positions, sos and eos included
};

// Builds `[sos/OTHER] + tokens + [eos/OTHER]`, with the tokens cropped to the
// first `max_text_len` first, padded with unk/OTHER to max_text_len + 2
// positions. With a `vocabulary`, a token whose word it lacks gets POS OTHER
// whatever its tag or word list (its vector is then the `unk` vector, which
// WordVectors::Index gives anyway); the word itself is kept in `words`.
// Without one, every word counts as known. `max_text_len` >= 0.
EvaluatorTokens MakeEvaluatorTokens(const std::vector<Token>& tokens,
                                    const WordVectors* vocabulary = nullptr,
                                    int max_text_len = 20);

}  // namespace comand::text
