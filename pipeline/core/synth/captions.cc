#include "pipeline/core/synth/captions.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>

#include <glog/logging.h>

#include "pipeline/core/synth/curves.h"

namespace comand::synth {
namespace {

struct Entry {
  const char* pos;    // tag; "NV" = noun/verb homograph, decided by context
  const char* lemma;  // token word (lemma for NOUN and VERB)
};

// Every word the templates use, with its tag and lemma.
// long-function-ok: a lexicon table, one entry a line.
const std::map<std::string, Entry>& Lexicon() {
  static const auto* lexicon = new std::map<std::string, Entry>{
      // determiners, pronouns, conjunctions, numbers
      {"a", {"DET", "a"}},
      {"the", {"DET", "the"}},
      {"his", {"DET", "his"}},
      {"their", {"DET", "their"}},
      {"both", {"DET", "both"}},
      {"someone", {"PRON", "someone"}},
      {"and", {"CCONJ", "and"}},
      {"two", {"NUM", "two"}},
      {"three", {"NUM", "three"}},
      {"four", {"NUM", "four"}},
      {"five", {"NUM", "five"}},
      {"six", {"NUM", "six"}},
      {"seven", {"NUM", "seven"}},
      {"eight", {"NUM", "eight"}},
      {"nine", {"NUM", "nine"}},
      {"ten", {"NUM", "ten"}},
      {"eleven", {"NUM", "eleven"}},
      {"twelve", {"NUM", "twelve"}},
      // adpositions and particles
      {"with", {"ADP", "with"}},
      {"in", {"ADP", "in"}},
      {"on", {"ADP", "on"}},
      {"into", {"ADP", "into"}},
      {"at", {"ADP", "at"}},
      {"along", {"ADP", "along"}},
      {"by", {"ADP", "by"}},
      {"of", {"ADP", "of"}},
      {"from", {"ADP", "from"}},
      {"up", {"ADP", "up"}},
      {"down", {"ADP", "down"}},
      {"to", {"ADP", "to"}},
      // adjectives and adverbs
      {"left", {"ADJ", "left"}},
      {"right", {"ADJ", "right"}},
      {"several", {"ADJ", "several"}},
      {"straight", {"ADJ", "straight"}},
      {"curved", {"ADJ", "curved"}},
      {"steady", {"ADJ", "steady"}},
      {"relaxed", {"ADJ", "relaxed"}},
      {"front", {"ADJ", "front"}},
      {"deep", {"ADJ", "deep"}},
      {"opposite", {"ADJ", "opposite"}},
      {"forward", {"ADV", "forward"}},
      {"slowly", {"ADV", "slowly"}},
      {"quickly", {"ADV", "quickly"}},
      {"briskly", {"ADV", "briskly"}},
      {"fast", {"ADV", "fast"}},
      {"ahead", {"ADV", "ahead"}},
      {"around", {"ADV", "around"}},
      {"twice", {"ADV", "twice"}},
      {"still", {"ADV", "still"}},
      {"apart", {"ADV", "apart"}},
      // nouns
      {"person", {"NOUN", "person"}},
      {"man", {"NOUN", "man"}},
      {"figure", {"NOUN", "figure"}},
      {"leg", {"NOUN", "leg"}},
      {"legs", {"NOUN", "leg"}},
      {"foot", {"NOUN", "foot"}},
      {"feet", {"NOUN", "foot"}},
      {"hand", {"NOUN", "hand"}},
      {"hands", {"NOUN", "hand"}},
      {"arm", {"NOUN", "arm"}},
      {"arms", {"NOUN", "arm"}},
      {"knee", {"NOUN", "knee"}},
      {"knees", {"NOUN", "knee"}},
      {"line", {"NOUN", "line"}},
      {"path", {"NOUN", "path"}},
      {"pace", {"NOUN", "pace"}},
      {"air", {"NOUN", "air"}},
      {"times", {"NOUN", "time"}},
      {"place", {"NOUN", "place"}},
      {"spot", {"NOUN", "spot"}},
      {"direction", {"NOUN", "direction"}},
      {"series", {"NOUN", "series"}},
      {"set", {"NOUN", "set"}},
      {"chest", {"NOUN", "chest"}},
      {"thighs", {"NOUN", "thigh"}},
      {"lap", {"NOUN", "lap"}},
      {"side", {"NOUN", "side"}},
      {"jacks", {"NOUN", "jack"}},
      // verbs
      {"walks", {"VERB", "walk"}},
      {"walking", {"VERB", "walk"}},
      {"strolls", {"VERB", "stroll"}},
      {"runs", {"VERB", "run"}},
      {"jogs", {"VERB", "jog"}},
      {"sprints", {"VERB", "sprint"}},
      {"leaps", {"VERB", "leap"}},
      {"hops", {"VERB", "hop"}},
      {"lands", {"VERB", "land"}},
      {"throws", {"VERB", "throw"}},
      {"boxes", {"VERB", "box"}},
      {"raises", {"VERB", "raise"}},
      {"lifts", {"VERB", "lift"}},
      {"bends", {"VERB", "bend"}},
      {"does", {"VERB", "do"}},
      {"performs", {"VERB", "perform"}},
      {"spreading", {"VERB", "spread"}},
      {"spreads", {"VERB", "spread"}},
      {"sits", {"VERB", "sit"}},
      {"takes", {"VERB", "take"}},
      {"rotates", {"VERB", "rotate"}},
      {"pivots", {"VERB", "pivot"}},
      {"face", {"VERB", "face"}},
      {"stays", {"VERB", "stay"}},
      {"starts", {"VERB", "start"}},
      {"greets", {"VERB", "greet"}},
      {"waving", {"VERB", "wave"}},
      {"stretched", {"VERB", "stretch"}},
      {"held", {"VERB", "hold"}},
      {"makes", {"VERB", "make"}},
      // noun/verb homographs
      {"kick", {"NV", "kick"}},
      {"kicks", {"NV", "kick"}},
      {"punch", {"NV", "punch"}},
      {"punches", {"NV", "punch"}},
      {"squat", {"NV", "squat"}},
      {"squats", {"NV", "squat"}},
      {"turn", {"NV", "turn"}},
      {"turns", {"NV", "turn"}},
      {"jump", {"NV", "jump"}},
      {"jumps", {"NV", "jump"}},
      {"waves", {"NV", "wave"}},
      {"steps", {"NV", "step"}},
      {"seat", {"NV", "seat"}},
      {"jumping", {"NV", "jumping"}},
  };
  return *lexicon;
}

// "walks" → "walk" as a verb; homographs keep their noun lemma otherwise,
// except "jumping" whose verb lemma is "jump".
std::string VerbLemma(const std::string& lemma) {
  return lemma == "jumping" ? "jump" : lemma;
}

std::vector<std::string> Words(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  for (char c : text + " ") {
    if (std::isalpha(static_cast<unsigned char>(c))) {
      word += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (c != '-') {  // hyphens are removed, not split on
      if (!word.empty()) words.push_back(word);
      word.clear();
    }
  }
  return words;
}

const char* CountWord(int n) {
  static const char* kWords[] = {"zero",
                                 "one",
                                 "two",
                                 "three",
                                 "four",
                                 "five",
                                 "six",
                                 "seven",
                                 "eight",
                                 "nine",
                                 "ten",
                                 "eleven",
                                 "twelve"};
  return kWords[std::min(12, std::max(0, n))];
}

// " twice", " three times", or "" for once.
std::string Times(int n) {
  if (n <= 1) return "";
  if (n == 2) return " twice";
  return std::string(" ") + CountWord(n) + " times";
}

void AddLocomotion(Action action,
                   const SynthParameters& p,
                   std::vector<std::string>* c) {
  const bool curve = p.turn_rate_dps != 0.0;
  const std::string dir = p.turn_rate_dps > 0.0 ? "left" : "right";
  const std::string line = curve ? "along a curved path to the " + dir
                                 : std::string("in a straight line");
  if (action == Action::kWalk) {
    const std::string pace = p.speed_mps < 1.0   ? " slowly"
                             : p.speed_mps > 1.3 ? " quickly"
                                                 : "";
    c->push_back("a person walks forward" + pace + ".");
    c->push_back("someone takes several steps forward.");
    c->push_back("a man walks " + line + ".");
    c->push_back("a figure walks at a steady pace.");
    if (p.speed_mps < 1.1)
      c->push_back("a person strolls forward at a relaxed pace.");
    if (p.speed_mps > 1.3) c->push_back("a person walks briskly forward.");
    if (p.variant.rfind("standing_start", 0) == 0)
      c->push_back("a person starts walking forward.");
  } else {
    c->push_back("a person runs forward.");
    c->push_back("a man runs fast " + line + ".");
    c->push_back("a person runs forward quickly.");
    if (p.speed_mps < 3.0)
      c->push_back("someone jogs forward at a steady pace.");
    if (p.speed_mps > 3.3) c->push_back("the person sprints ahead.");
  }
}

void AddJumps(Action action,
              const SynthParameters& p,
              std::vector<std::string>* c) {
  const std::string times = Times(p.repetitions);
  if (action == Action::kJumpingJack) {
    c->push_back("a person does jumping jacks.");
    c->push_back("someone performs jumping jacks.");
    c->push_back("a man jumps and spreads his arms and legs.");
    c->push_back("a person jumps spreading the arms and legs.");
    c->push_back("someone does a set of jumping jacks.");
    if (p.repetitions >= 2 && p.repetitions <= 12) {
      c->push_back(std::string("a person does ") + CountWord(p.repetitions) +
                   " jumping jacks.");
    }
  } else if (p.distance_m > 0.0) {
    c->push_back("a person jumps forward" + times + ".");
    c->push_back("someone leaps forward" + times + ".");
    c->push_back("a man bends his knees and jumps forward.");
    c->push_back("the person jumps ahead and lands on both feet.");
    c->push_back("a person hops forward with both feet" + times + ".");
  } else {
    c->push_back("a person jumps up" + times + ".");
    c->push_back("someone bends the knees and jumps in place.");
    c->push_back("a man jumps in place" + times + ".");
    c->push_back("the person leaps into the air" + times + ".");
    c->push_back("a person jumps up and lands on both feet.");
  }
}

void AddGestures(Action action,
                 const SynthParameters& p,
                 std::vector<std::string>* c) {
  const bool left =
      action == Action::kKickLeft || action == Action::kWaveLeftHand;
  const std::string side = left ? "left" : "right";
  if (action == Action::kKickLeft || action == Action::kKickRight) {
    c->push_back("a person kicks" + Times(p.repetitions) + " with the " + side +
                 " leg.");
    c->push_back("someone kicks forward with their " + side + " foot.");
    c->push_back("a man does a front kick with his " + side + " leg.");
    c->push_back("the person lifts the " + side + " knee and kicks forward.");
    c->push_back("a person kicks the air with the " + side + " leg.");
  } else if (action == Action::kPunch) {
    c->push_back("a person punches forward.");
    c->push_back("someone throws punches with both hands.");
    c->push_back("a man boxes in place.");
    c->push_back(p.repetitions >= 3
                     ? "the person punches the air several times."
                     : "the person punches the air.");
    if (p.repetitions >= 3)
      c->push_back("a person throws a series of punches.");
  } else {
    c->push_back("a person waves with the " + side + " hand.");
    c->push_back("someone raises the " + side + " hand and waves.");
    c->push_back("a man waves his " + side + " hand from side to side.");
    c->push_back("the person lifts the " + side + " arm and waves.");
    c->push_back("a person greets someone by waving the " + side + " hand.");
  }
}

void AddWholeBody(Action action,
                  const SynthParameters& p,
                  std::vector<std::string>* c) {
  if (action == Action::kSquat) {
    const bool many = p.repetitions >= 2;
    c->push_back("a person squats down" + Times(p.repetitions) + ".");
    c->push_back(many ? "someone does squats." : "someone does a squat.");
    c->push_back("a man bends his knees and squats down.");
    if (p.amplitude > 0.33) {
      c->push_back(many ? "the person performs deep squats."
                        : "the person performs a deep squat.");
    }
    if (p.variant == "arms_forward")
      c->push_back("a person squats with arms stretched forward.");
    if (p.variant == "hands_at_chest") {
      c->push_back("a person squats with the hands held at the chest.");
    }
  } else if (action == Action::kSitDown) {
    c->push_back("a person sits down.");
    c->push_back("someone slowly sits down.");
    c->push_back("a man bends his knees and sits down.");
    c->push_back("the person sits down and stays still.");
    c->push_back("a person takes a seat.");
    c->push_back(p.variant == "hands_in_lap"
                     ? "someone sits down with the hands in the lap."
                     : "someone sits down with the hands on the thighs.");
  } else {  // turn in place
    const std::string dir = p.turn_angle_deg > 0.0 ? "left" : "right";
    const bool around = std::abs(p.turn_angle_deg) >= 150.0;
    c->push_back("a person turns to the " + dir + ".");
    c->push_back("someone turns " + dir + " in place.");
    c->push_back(around ? "a man turns around."
                        : "a man turns " + dir + " on the spot.");
    c->push_back("the person rotates to the " + dir + ".");
    c->push_back("a person pivots to the " + dir + ".");
    c->push_back(around ? "someone turns to face the opposite direction."
                        : "someone makes a turn to the " + dir + ".");
  }
}

}  // namespace

std::vector<std::string> CaptionCandidates(Action action,
                                           const SynthParameters& params) {
  std::vector<std::string> c;
  switch (action) {
    case Action::kWalk:
    case Action::kRun:
      AddLocomotion(action, params, &c);
      break;
    case Action::kJump:
    case Action::kJumpingJack:
      AddJumps(action, params, &c);
      break;
    case Action::kKickLeft:
    case Action::kKickRight:
    case Action::kPunch:
    case Action::kWaveLeftHand:
    case Action::kWaveRightHand:
      AddGestures(action, params, &c);
      break;
    case Action::kSquat:
    case Action::kSitDown:
    case Action::kTurnInPlace:
      AddWholeBody(action, params, &c);
      break;
  }
  return c;
}

std::vector<SynthCaption> PickCaptions(Action action,
                                       const SynthParameters& params,
                                       int count,
                                       Rng* rng) {
  std::vector<std::string> pool = CaptionCandidates(action, params);
  CHECK_GE(static_cast<int>(pool.size()), count);
  std::vector<SynthCaption> captions;
  for (int i = 0; i < count; ++i) {  // partial Fisher–Yates
    const int j = rng->Int(i, static_cast<int>(pool.size()) - 1);
    std::swap(pool[i], pool[j]);
    captions.push_back({pool[i], TokenizeCaption(pool[i])});
  }
  return captions;
}

std::vector<std::string> TokenizeCaption(const std::string& text) {
  const std::vector<std::string> words = Words(text);
  const auto& lexicon = Lexicon();
  std::vector<std::string> tags(words.size()), lemmas(words.size());
  for (size_t i = 0; i < words.size(); ++i) {
    const auto it = lexicon.find(words[i]);
    CHECK(it != lexicon.end())
        << "caption word '" << words[i] << "' not in the lexicon: " << text;
    tags[i] = it->second.pos;
    lemmas[i] = it->second.lemma;
  }
  for (size_t i = 0; i < words.size(); ++i) {
    const std::string prev = i > 0 ? tags[i - 1] : "";
    const std::string next = i + 1 < words.size() ? tags[i + 1] : "";
    const std::string next_word = i + 1 < words.size() ? words[i + 1] : "";
    if (tags[i] == "NV") {  // "does squats" vs "a person squats"
      const bool noun = prev == "DET" || prev == "ADJ" || prev == "NUM" ||
                        prev == "VERB" || prev == "ADP";
      tags[i] = noun ? "NOUN" : "VERB";
      if (!noun) lemmas[i] = VerbLemma(lemmas[i]);
    } else if (words[i] == "left" || words[i] == "right") {
      // "the left leg" (ADJ), "to the left" (NOUN), "turns left" (ADV).
      const bool noun_follows = next == "NOUN" || next == "NV";
      tags[i] = noun_follows ? "ADJ" : prev == "DET" ? "NOUN" : "ADV";
    } else if (words[i] == "to") {  // "to face" vs "to the left"
      const auto it = lexicon.find(next_word);
      tags[i] = it != lexicon.end() && std::string(it->second.pos) == "VERB"
                    ? "PART"
                    : "ADP";
    }
  }
  std::vector<std::string> tokens;
  for (size_t i = 0; i < words.size(); ++i)
    tokens.push_back(lemmas[i] + "/" + tags[i]);
  return tokens;
}

bool IsValidToken(const std::string& token) {
  const size_t slash = token.find('/');
  if (slash == std::string::npos || slash == 0) return false;
  for (size_t i = 0; i < slash; ++i) {
    if (!std::islower(static_cast<unsigned char>(token[i]))) return false;
  }
  const std::string tag = token.substr(slash + 1);
  return std::find_if(kPosTags.begin(), kPosTags.end(), [&](const char* t) {
           return tag == t;
         }) != kPosTags.end();
}

}  // namespace comand::synth
