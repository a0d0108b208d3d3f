#pragma once
// Template captions of the synthetic actions in HumanML3D's text format
// (humanml3d-format.md §11): a lower-case sentence and its `word/POS`
// tokens, with NOUN and VERB tokens lemmatised (except "left"), hyphens and
// punctuation dropped. Tags come from a fixed lexicon with a few context
// rules (noun/verb homographs, "left"/"right", "to"), so every token has one
// of kPosTags.

#include <array>
#include <string>
#include <vector>

#include "pipeline/core/synth/synth.h"

namespace comand::synth {

class Rng;

// The universal POS tags the captions use.
constexpr std::array<const char*, 10> kPosTags = {
    "VERB", "NOUN", "DET", "ADP", "ADJ", "ADV", "PRON", "CCONJ", "PART", "NUM"};

// Every phrasing that fits `action` with these parameters (≥ 3; some
// mention the side, direction, count or speed the generator chose).
std::vector<std::string> CaptionCandidates(Action action,
                                           const SynthParameters& params);

// `count` distinct candidates picked with `rng`, tokenised.
std::vector<SynthCaption> PickCaptions(Action action,
                                       const SynthParameters& params,
                                       int count,
                                       Rng* rng);

// Tokens of one caption. CHECK-fails on a word outside the lexicon (the
// templates are fixed, so that is a bug).
std::vector<std::string> TokenizeCaption(const std::string& text);

// True for "word/TAG" with a non-empty lower-case alphabetic word and a tag
// of kPosTags.
bool IsValidToken(const std::string& token);

}  // namespace comand::synth
