// A hook on the commits of this test process: test_protocol defines rename(), which
// Writer::commit (sim/io/h5md.cpp) calls to put PATH.tmp over PATH, and calls the hook after
// each commit. A forked child sets it to kill itself at the commit the test chose, so the
// kill lands mid-run however fast the run is (no race with the run's own end).
#pragma once
#include <functional>
#include <string>

namespace granular::test {

// `hook(path)` after every successful commit of `path`; an empty function removes it.
void on_commit(std::function<void(const std::string&)> hook);

}  // namespace granular::test
