// The payload of one query ray in the ray-tracing-pipeline variant: the closest accepted face
// (closest-hit shader); a negative distance: none (the miss shader leaves it).
struct QueryPayload
{
  float exitDistance;
  uint exitTriangle;
};
