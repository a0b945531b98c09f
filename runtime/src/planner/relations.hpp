// Private helpers shared by goal evaluation and candidate scoring.
#pragma once

#include <span>

#include "pushgn/relations.hpp"

namespace pushgn::detail {

// How far object i moved and turned between two scenes.
StayPutResult stay_put_of(const Scene& before, const Scene& after, int i, const RelationThresholds& thresholds);

// Whether object i is a subject of a relation of the goal.
bool is_subject(const Goal& goal, int i);

// Whether the stay-put constraint covers object i (no subject, not marked movable).
bool must_stay_put(const Goal& goal, std::span<const char> movable, int i);

// Throws Error unless every relation names two distinct objects of a scene of n objects.
void check_relations(const Goal& goal, std::size_t n, const std::string& where);

}  // namespace pushgn::detail
