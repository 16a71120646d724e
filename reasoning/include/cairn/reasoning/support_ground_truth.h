// cairn-forward: moved to cairn/eval/support_ground_truth.h; remove after merge
#pragma once
#include "cairn/eval/support_ground_truth.h"
