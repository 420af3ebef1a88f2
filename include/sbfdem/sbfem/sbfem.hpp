#pragma once
// The scaled boundary polygon element on its own: include this to use S-elements without any DEM.
#include "sbfdem/sbfem/coefficients.hpp"
#include "sbfdem/sbfem/decomposition.hpp"
#include "sbfdem/sbfem/edge_divisions.hpp"
#include "sbfdem/sbfem/element.hpp"
#include "sbfdem/sbfem/line_element.hpp"
#include "sbfdem/sbfem/material.hpp"
#include "sbfdem/sbfem/quasi_static.hpp"
#include "sbfdem/sbfem/stress.hpp"
