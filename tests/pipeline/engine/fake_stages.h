#pragma once
// Small stages for testing the engine without real data: each writes files
// whose content depends on its parameters and inputs, so caching and
// staleness can be observed.

#include <memory>
#include <string>

#include "pipeline/engine/registry.h"

namespace comand::testing {

// A graph a -> b -> c with a training stage t (checkpointed) feeding c:
//   a: writes a.txt = "a:<value>" (section `a`, key `value`, default 1);
//      with `slow_bytes` > 0 it writes an HDF5 file of that many bytes in
//      slow chunks (for kill tests)
//   b: writes b.txt = upper-case of a.txt + its own `suffix`
//   t: "trains" for `steps` steps (sleeping `step_ms`), checkpointing every
//      step; writes t.txt with the sum of the step numbers it ran, resumed
//      steps included, and how many steps ran in this process (timing only)
//   c: writes c.txt from b.txt and t.txt
Registry FakeRegistry();

// Code version of stage b, so tests can simulate a code change.
void SetFakeCodeVersion(const std::string& version);

}  // namespace comand::testing
