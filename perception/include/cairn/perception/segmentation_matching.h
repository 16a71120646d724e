// cairn-forward: moved to cairn/eval/segmentation_matching.h; remove after merge
#pragma once
#include "cairn/eval/segmentation_matching.h"
