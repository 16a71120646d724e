# The probabilistic support graph of one scene. Topic /cairn/support_graph by default
# (RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1).
Header header
Table table
geometry_msgs/Vector3 gravity     # m/s^2
ObjectDistribution[] objects      # sorted by id
int32[] object_ids                # the objects the graph is about (fitted), ascending
bool probabilistic                # Monte Carlo estimate (else one deterministic scene)
string method                     # analysis of each sample: "steq" or "steq-sp"
uint32 samples                    # m
uint64 seed                       # seed of the sample streams
uint32 failed_samples             # samples that could not be analysed
uint32 lp_failures                # samples in which some LP failed
SupportEdge[] edges               # count > 0, sorted (supporter, supported)
# Per-sample edge sets, flattened: sample i's edges are edges[sample_edge_indices[k]] for k in
# [sample_edge_offsets[i], sample_edge_offsets[i+1]). Either empty or m + 1 offsets.
uint32[] sample_edge_offsets
uint32[] sample_edge_indices
string[] warnings
# The standing-scene posterior ("prob-rest"); for the paper's posterior standing and conditioned
# are false, drawn = samples, the rest 0 / empty.
bool standing                     # the draws include the reach alternatives
bool conditioned                  # the probabilities are conditioned on the scene standing
uint32 drawn                      # scenes drawn (>= samples)
uint32 stood                      # of those, the ones that stand after the redraws
uint32 stood_as_drawn             # of those, the ones that stand as drawn
uint32 redraws                    # object redraws made in all draws
uint32 repair_analyses            # analyses of the redraw rounds
uint32[] sample_draws             # empty (sample i is draw i) or one per sample, ascending
# Per-sample redrawn objects, flattened: sample i's are (sample_redraw_objects[k],
# sample_redraw_attempts[k]) for k in [sample_redraw_offsets[i], sample_redraw_offsets[i+1]),
# object ids ascending, attempts >= 1. Either empty (no redraws) or m + 1 offsets.
uint32[] sample_redraw_offsets
int32[] sample_redraw_objects
uint32[] sample_redraw_attempts
