// cairn-forward: moved to cairn/synthetic/scene_builder.h; remove after merge
#pragma once
#include "cairn/synthetic/scene_builder.h"
