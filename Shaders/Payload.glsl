// The payload of one query ray in the ray-tracing-pipeline variant.
struct QueryPayload
{
  float exitDistance;   // closest (exit) face: see closestFace in TraversePipeline.rgen; negative: none
  uint exitTriangle;
  float entryDistance;  // closest entry face (no cell before it); negative: none
  uint entryTriangle;
};
