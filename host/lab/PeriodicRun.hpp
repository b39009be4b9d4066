/// \file PeriodicRun.hpp
/// \brief Forwarding header: the cell measures lab::cell_matrix and
///        lab::periodic_mandel_strain are declared in host/lab/PeriodicLab.hpp; the
///        periodic recipe runner is in host/app/lab/PeriodicRun.hpp. Kept only for
///        host/homog/CheckpointSampling.hpp, which includes this path; remove it once that
///        include is gone.
#pragma once

#include "host/lab/PeriodicLab.hpp"
