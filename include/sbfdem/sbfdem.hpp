#pragma once
// sbfdem: everything in one include, for users (sbfdem's own headers never include this file).
// One line per public header, sorted; the ctest `headers_umbrella` fails when one is missing.
// Not included: sbfdem/testing/ (helpers for unit-testing your own policies; include them
// explicitly) and any detail/ directory (internals, pulled in by the headers that need them).
#include "sbfdem/breakage/criteria.hpp"
#include "sbfdem/breakage/criterion.hpp"
#include "sbfdem/breakage/decision.hpp"
#include "sbfdem/breakage/fragments.hpp"
#include "sbfdem/breakage/grain.hpp"
#include "sbfdem/breakage/principal.hpp"
#include "sbfdem/breakage/split_rules.hpp"
#include "sbfdem/breakage/strength.hpp"
#include "sbfdem/core/detection.hpp"
#include "sbfdem/core/error.hpp"
#include "sbfdem/core/math.hpp"
#include "sbfdem/experiments/breakage_indices.hpp"
#include "sbfdem/experiments/grain_size.hpp"
#include "sbfdem/experiments/psd.hpp"
#include "sbfdem/experiments/voronoi_specimen.hpp"
#include "sbfdem/geometry/clip.hpp"
#include "sbfdem/geometry/polygon.hpp"
#include "sbfdem/geometry/properties.hpp"
#include "sbfdem/geometry/validate.hpp"
#include "sbfdem/io/csv.hpp"
#include "sbfdem/io/gnuplot.hpp"
#include "sbfdem/io/progress.hpp"
#include "sbfdem/io/vtk.hpp"
#include "sbfdem/version.hpp"
