#pragma once
// Everything of the differentiable core in one include.
#include "ho2/ad/adam.hpp"
#include "ho2/ad/distributions.hpp"
#include "ho2/ad/grad_clip.hpp"
#include "ho2/ad/modules.hpp"
#include "ho2/ad/ops.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/ad/tape.hpp"
#include "ho2/rng.hpp"
#include "ho2/threads.hpp"
