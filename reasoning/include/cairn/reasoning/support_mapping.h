// cairn-forward: moved to cairn/eval/support_mapping.h; remove after merge
#pragma once
#include "cairn/eval/support_mapping.h"
