// The analysis asks the stop check inside its long loops: from Python (vipro.analyze) a Ctrl-C is
// seen there, not at the end of a stage that can take a minute.
#include <catch2/catch.hpp>

#include "vipro/analysis/spectrum.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/scene/scene.hpp"

using namespace vipro;

namespace {

// a check that asks to stop, installed for one test's scope
struct StopAsked {
  StopAsked() { stop::install([] { return true; }); }
  ~StopAsked() { stop::install(nullptr); }
};

}  // namespace

TEST_CASE("a stop asked while the lifted roots are refined or the modes are weighed ends the analysis", "[analysis]") {
  // an irregular graph with one delay: ρ comes from det P(z), by Aberth iteration on the lifted roots
  const scene::Model m = scene::load_default({"physics.enabled=false", "network.topology=\"random\"",
                                              "network.agents=10", "network.p=0.4", "network.delay=12",
                                              "gain.mode=constant"});
  const analysis::LinearModel lm{&m.consensus.graph(), m.consensus.def().rule, m.consensus.delay(),
                                 m.consensus.def().network.link_delay};
  const analysis::Spectrum s = analysis::laplacian_spectrum(m.consensus.graph());
  analysis::RadiusTracker tracker(lm, s);
  const double rho = tracker.at(0.1).rho;  // the first gain is solved dense; the next continue from its roots
  {
    const StopAsked asked;
    CHECK_THROWS_AS(tracker.at(0.11), Stopped);
    CHECK_THROWS_AS(analysis::predict_settling(lm, 0.1, m.consensus.initial(), 1, 1e-3), Stopped);
  }
  // without the check, the same calls answer
  analysis::RadiusTracker fresh(lm, s);
  CHECK(fresh.at(0.1).rho == rho);
  CHECK(fresh.at(0.11).rho > 0.0);
  CHECK_NOTHROW(analysis::predict_settling(lm, 0.1, m.consensus.initial(), 1, 1e-3));
}
