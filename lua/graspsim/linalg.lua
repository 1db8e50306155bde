-- graspsim.linalg: the little vector and pose algebra that Lua scripts need.
-- vectors are {x, y, z}; poses are 4x4 row arrays {{r11, r12, r13, px}, ..., {0, 0, 0, 1}}
-- (the convention of every graspsim binding: X_AB is the pose of frame B in frame A).
local M = {}

-- vectors
function M.add(a, b, s)
  s = s or 1
  return { a[1] + s * b[1], a[2] + s * b[2], a[3] + s * b[3] }
end
function M.sub(a, b) return { a[1] - b[1], a[2] - b[2], a[3] - b[3] } end
function M.scale(a, s) return { a[1] * s, a[2] * s, a[3] * s } end
function M.dot(a, b) return a[1] * b[1] + a[2] * b[2] + a[3] * b[3] end
function M.cross(a, b)
  return { a[2] * b[3] - a[3] * b[2], a[3] * b[1] - a[1] * b[3], a[1] * b[2] - a[2] * b[1] }
end
function M.norm(a) return math.sqrt(M.dot(a, a)) end
function M.distance(a, b) return M.norm(M.sub(a, b)) end
-- the unit vector along a; raises for a zero vector
function M.unit(a)
  local n = M.norm(a)
  if not (n > 0) then error("linalg.unit: zero or NaN vector", 2) end
  return M.scale(a, 1 / n)
end

-- poses
function M.identity()
  return { { 1, 0, 0, 0 }, { 0, 1, 0, 0 }, { 0, 0, 1, 0 }, { 0, 0, 0, 1 } }
end
function M.translation(p)
  return { { 1, 0, 0, p[1] }, { 0, 1, 0, p[2] }, { 0, 0, 1, p[3] }, { 0, 0, 0, 1 } }
end
-- X_AC = X_AB * X_BC
function M.mul(A, B)
  local C = {}
  for i = 1, 4 do
    C[i] = {}
    for j = 1, 4 do
      C[i][j] = A[i][1] * B[1][j] + A[i][2] * B[2][j] + A[i][3] * B[3][j] + A[i][4] * B[4][j]
    end
  end
  return C
end
-- the inverse of a rigid transform
function M.inverse(X)
  local R = { { X[1][1], X[2][1], X[3][1] }, { X[1][2], X[2][2], X[3][2] }, { X[1][3], X[2][3], X[3][3] } }
  local p = { X[1][4], X[2][4], X[3][4] }
  local Y = {}
  for i = 1, 3 do
    Y[i] = { R[i][1], R[i][2], R[i][3], -(R[i][1] * p[1] + R[i][2] * p[2] + R[i][3] * p[3]) }
  end
  Y[4] = { 0, 0, 0, 1 }
  return Y
end
-- p_A = X_AB * p_B (a point)
function M.apply(X, p)
  return {
    X[1][1] * p[1] + X[1][2] * p[2] + X[1][3] * p[3] + X[1][4],
    X[2][1] * p[1] + X[2][2] * p[2] + X[2][3] * p[3] + X[2][4],
    X[3][1] * p[1] + X[3][2] * p[2] + X[3][3] * p[3] + X[3][4],
  }
end
-- v_A = R_AB * v_B (a direction)
function M.rotate(X, v)
  return {
    X[1][1] * v[1] + X[1][2] * v[2] + X[1][3] * v[3],
    X[2][1] * v[1] + X[2][2] * v[2] + X[2][3] * v[3],
    X[3][1] * v[1] + X[3][2] * v[2] + X[3][3] * v[3],
  }
end
-- the rotation Rz(yaw) Ry(pitch) Rx(roll) (rad) as a transform: roll about x first, then
-- pitch about y, then yaw about z, all about the fixed axes
function M.rpy(roll, pitch, yaw)
  local cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
  return {
    { cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, 0 },
    { sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, 0 },
    { -sp, cp * sr, cp * cr, 0 },
    { 0, 0, 0, 1 },
  }
end

function M.position(X) return { X[1][4], X[2][4], X[3][4] } end
-- column j (1..3) of the rotation: frame B's axis j in frame A
function M.axis(X, j) return { X[1][j], X[2][j], X[3][j] } end
-- the rotation angle (rad) between the orientations of two poses
function M.rotation_angle(A, B)
  local tr = 0
  for i = 1, 3 do for k = 1, 3 do tr = tr + A[k][i] * B[k][i] end end
  local c = math.max(-1, math.min(1, (tr - 1) / 2))
  return math.acos(c)
end

return M
