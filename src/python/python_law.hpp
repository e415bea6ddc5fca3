#pragma once
// Internal: a law written in Python, behind the protocol seam (core/protocol.hpp, docs/python.md).
// Once per step and coordinate the engine calls f(k, x, held, gain) with read-only numpy views of
// x_c(k) and of what the agents hold (x_c(k - d) under the uniform delay), and copies the array
// f returns into x_c(k+1).

#include "bindings.hpp"
#include "vipro/core/protocol.hpp"

namespace vipro::python {

// a factory for core::ConsensusDef::law; refuses what the views cannot show (per-link networks,
// per-agent gains, second-order laws)
core::LawFactory python_law(py::object f, core::UpdateRule rule, std::int32_t dimensions);

// the scene as given, or a copy with a Python law in place of its own (law not None) and with
// network.loss_adjustable (a link's loss set between steps)
std::shared_ptr<const scene::Model> model_for(const Scene& scene, const py::object& law, bool adjustable_loss = false);

}  // namespace vipro::python
