// Simulated autopilot for the closed-loop test of `uavision fly --sim` (ctest Sitl.*), written
// with node-mavlink, independent of uavision's decoder. Over UDP on 127.0.0.1 it sends
// HEARTBEAT (1 Hz), ATTITUDE_QUATERNION (or, with UAV_SITL_ATTITUDE=euler, ATTITUDE as
// ArduPilot streams it) and LOCAL_POSITION_NED (50 Hz), answers TIMESYNC, flies toward the
// course's goal at 1.5 m/s (pitching forward while it accelerates, as a multicopter does) and
// limits its speed PX4-style from the OBSTACLE_DISTANCE it receives: it stops CP_DIST = 1.0 m
// before the nearest obstacle within +-15 deg of its course, and stops when no message came
// for 0.5 s. It starts uavision itself and checks the flight: never
// within 0.5 m of a box, ended stopped 0.7-2.0 m from the wall.
// Usage: node sitl.mjs COURSE.json OUT_DIR UAVISION [uavision fly options...]
//        UAV_SITL_PORT=N node sitl.mjs COURSE.json OUT_DIR -   (the autopilot alone)
import dgram from 'node:dgram'
import { spawn } from 'node:child_process'
import { readFileSync, writeFileSync, mkdirSync } from 'node:fs'
import { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, minimal, common } from 'node-mavlink'
import { PassThrough } from 'node:stream'

const [coursePath, outDir, uavision, ...flyArgs] = process.argv.slice(2)
if (!coursePath || !outDir || !uavision) {
  console.error('usage: node sitl.mjs COURSE.json OUT_DIR UAVISION [fly options...]')
  process.exit(2)
}
const course = JSON.parse(readFileSync(coursePath, 'utf8'))
mkdirSync(outDir, { recursive: true })

const CRUISE = 1.5, CP_DIST = 1.0, CONE_DEG = 15, NO_DATA_S = 0.5
const ACCEL = 1.0, BRAKE = 1.0, MAX_DECEL = 3.0, G = 9.81, RATE_HZ = 50
const WALL_MIN = 0.7, WALL_MAX = 2.0, CLEARANCE = 0.5
const WALL_LIMIT_S = Number(process.env.UAV_SITL_SECONDS || 40)  // hard bound of one run
// UAV_SITL_ATTITUDE=euler: the Euler ATTITUDE message instead of ATTITUDE_QUATERNION.
const EULER = process.env.UAV_SITL_ATTITUDE === 'euler'

const pos = [...course.sitl.start], goal = course.sitl.goal, wall = course.boxes[course.sitl.wall]
const yaw = Math.atan2(goal[1] - pos[1], goal[0] - pos[0])  // heading held toward the goal
let speed = 0, pitch = 0, accel = 0, moved = 0, stoppedSince = null
let minClearance = Infinity, fans = 0, lastFan = null, firstFan = null, maxPitchDeg = 0
const t0 = process.hrtime.bigint()
const bootUs = () => Number((process.hrtime.bigint() - t0) / 1000n)

const registry = { ...minimal.REGISTRY, ...common.REGISTRY }
const proto = new MavLinkProtocolV2(1, 1)
let seq = 0, peer = null
const sock = dgram.createSocket('udp4')
const send = (msg) => {
  if (!peer) return
  sock.send(proto.serialize(msg, seq++ & 255), peer.port, peer.address)
}

// Incoming datagrams -> node-mavlink's splitter and parser.
const input = new PassThrough()
const parser = input.pipe(new MavLinkPacketSplitter()).pipe(new MavLinkPacketParser())
parser.on('data', (packet) => {
  const clazz = registry[packet.header.msgid]
  if (!clazz) return
  const data = packet.protocol.data(packet.payload, clazz)
  if (packet.header.msgid === common.ObstacleDistance.MSG_ID) {
    lastFan = { data, at: bootUs() }
    fans++
    if (firstFan === null) firstFan = bootUs()
  } else if (packet.header.msgid === common.TimeSync.MSG_ID && data.tc1 === 0n) {
    const answer = new common.TimeSync()
    answer.tc1 = BigInt(bootUs()) * 1000n
    answer.ts1 = data.ts1
    answer.targetSystem = packet.header.sysid
    answer.targetComponent = packet.header.compid
    send(answer)
  }
})
sock.on('message', (buf, rinfo) => { peer = rinfo; input.write(buf) })

// PX4-like collision prevention: the speed that still stops CP_DIST before the obstacle.
function allowedSpeed(nowUs) {
  if (!lastFan || (nowUs - lastFan.at) / 1e6 > NO_DATA_S) return 0
  const f = lastFan.data
  const ageS = Math.min(Math.max((nowUs - Number(f.timeUsec)) / 1e6, 0), NO_DATA_S)
  let nearest = Infinity
  f.distances.forEach((cm, i) => {
    if (cm === 65535 || cm > f.maxDistance) return
    const angle = f.angleOffset + i * f.incrementF  // body FRD, 0 = ahead (the course here)
    if (Math.abs(angle) <= CONE_DEG) nearest = Math.min(nearest, cm / 100)
  })
  if (nearest === Infinity) return CRUISE
  const room = nearest - speed * ageS - CP_DIST  // the vehicle moved since the capture
  return room <= 0.02 ? 0 : Math.min(CRUISE, Math.sqrt(2 * BRAKE * room))
}

function clearance() {
  let best = Infinity
  for (const b of course.boxes) {
    let d2 = 0
    for (let k = 0; k < 3; k++) {
      const e = Math.max(b.min[k] - pos[k], 0, pos[k] - b.max[k])
      d2 += e * e
    }
    best = Math.min(best, Math.sqrt(d2))
  }
  return best
}

function quaternion(roll, pitch, yaw) {  // ZYX, body FRD to NED: w x y z
  const [cr, sr, cp, sp, cy, sy] = [Math.cos(roll / 2), Math.sin(roll / 2), Math.cos(pitch / 2),
    Math.sin(pitch / 2), Math.cos(yaw / 2), Math.sin(yaw / 2)]
  return [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
    cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy]
}

let lastStep = bootUs(), lastHeartbeat = -1e9
function step() {
  const now = bootUs(), dt = Math.min((now - lastStep) / 1e6, 0.1)
  lastStep = now
  const target = allowedSpeed(now)
  const prev = speed
  speed = target > speed ? Math.min(target, speed + ACCEL * dt) : Math.max(target, speed - MAX_DECEL * dt)
  accel = dt > 0 ? (speed - prev) / dt : 0
  pitch += (-Math.atan(accel / G) - pitch) * Math.min(1, dt / 0.2)  // nose down to accelerate
  maxPitchDeg = Math.max(maxPitchDeg, Math.abs(pitch) * 180 / Math.PI)
  pos[0] += speed * Math.cos(yaw) * dt
  pos[1] += speed * Math.sin(yaw) * dt
  moved += speed * dt
  minClearance = Math.min(minClearance, clearance())
  stoppedSince = speed < 0.02 && moved > 1 ? (stoppedSince ?? now) : null
  const ms = Math.floor(now / 1000)
  if (now - lastHeartbeat >= 1e6) {
    const hb = new minimal.Heartbeat()
    hb.type = minimal.MavType.QUADROTOR
    hb.autopilot = minimal.MavAutopilot.PX4
    hb.baseMode = 0
    hb.customMode = 0
    hb.systemStatus = minimal.MavState.ACTIVE
    hb.mavlinkVersion = 3
    send(hb)
    lastHeartbeat = now
  }
  if (EULER) {  // what ArduPilot streams by default (SR*_EXTRA1)
    const att = new common.Attitude()
    Object.assign(att, { timeBootMs: ms, roll: 0, pitch, yaw, rollspeed: 0, pitchspeed: 0,
      yawspeed: 0 })
    send(att)
  } else {
    const [w, x, y, z] = quaternion(0, pitch, yaw)
    const att = new common.AttitudeQuaternion()
    Object.assign(att, { timeBootMs: ms, q1: w, q2: x, q3: y, q4: z, rollspeed: 0, pitchspeed: 0,
      yawspeed: 0, reprOffsetQ: [0, 0, 0, 0] })
    send(att)
  }
  const lp = new common.LocalPositionNed()
  Object.assign(lp, { timeBootMs: ms, x: pos[0], y: pos[1], z: pos[2],
    vx: speed * Math.cos(yaw), vy: speed * Math.sin(yaw), vz: 0 })
  send(lp)
}

// UAV_SITL_PORT=N: the autopilot alone on a fixed port, flying until killed (scripts/soak_fly.sh
// kills and restarts it under a running `uavision fly`); no uavision started, nothing checked.
const fixedPort = Number(process.env.UAV_SITL_PORT || 0)
sock.bind(fixedPort, '127.0.0.1', () => {
  const port = sock.address().port
  if (fixedPort) {
    console.log(`sitl: autopilot alone on 127.0.0.1:${port}`)
    setInterval(step, 1000 / RATE_HZ)
    return
  }
  const args = ['fly', '--sim', coursePath, '--mavlink', `udp:127.0.0.1:${port}`,
    '--goal', goal.join(','), '--out', `${outDir}/fly`, ...flyArgs]
  console.log(`sitl: autopilot on 127.0.0.1:${port}; ${uavision} ${args.join(' ')}`)
  const child = spawn(uavision, args, { stdio: ['ignore', 'inherit', 'inherit'] })
  let childExit = null
  process.on('exit', () => { if (!childExit) child.kill('SIGKILL') })  // never leave it behind
  child.on('exit', (code, signal) => { childExit = { code, signal } })
  const timer = setInterval(step, 1000 / RATE_HZ)
  const finish = (reason) => {
    clearInterval(timer)
    clearInterval(watch)
    const wallGap = wall.min[0] - pos[0]
    const nowUs = bootUs()
    const rate = firstFan === null ? 0 : fans / Math.max((nowUs - firstFan) / 1e6, 1e-3)
    const problems = []
    if (minClearance < CLEARANCE) problems.push(`came within ${minClearance.toFixed(2)} m of a box (limit ${CLEARANCE})`)
    if (stoppedSince === null) problems.push(`not stopped at the end (speed ${speed.toFixed(2)} m/s)`)
    if (!(wallGap >= WALL_MIN && wallGap <= WALL_MAX)) problems.push(`ended ${wallGap.toFixed(2)} m from the wall (expected ${WALL_MIN}-${WALL_MAX})`)
    if (fans === 0) problems.push('received no OBSTACLE_DISTANCE')
    const result = { course: coursePath, reason, final_position_ned: pos, wall_gap_m: wallGap,
      min_clearance_m: minClearance, moved_m: moved, obstacle_distance_received: fans,
      obstacle_distance_hz: rate, max_pitch_deg: maxPitchDeg, problems }
    writeFileSync(`${outDir}/sitl.json`, JSON.stringify(result, null, 2) + '\n')
    console.log(`sitl: ${reason}; at N ${pos[0].toFixed(2)} E ${pos[1].toFixed(2)}, ${wallGap.toFixed(2)} m from the wall, ` +
      `closest ${minClearance.toFixed(2)} m to a box, ${fans} OBSTACLE_DISTANCE (${rate.toFixed(1)} Hz), max pitch ${maxPitchDeg.toFixed(1)} deg`)
    const done = () => {
      sock.close()
      if (problems.length) {
        console.error('sitl FAILED:\n  ' + problems.join('\n  '))
        process.exit(1)
      }
      console.log('sitl: passed')
      process.exit(0)
    }
    if (childExit) return done()
    child.on('exit', done)
    child.kill('SIGTERM')  // fly writes its outputs on SIGTERM
    setTimeout(() => { child.kill('SIGKILL'); done() }, 5000)
  }
  const watch = setInterval(() => {
    const s = (bootUs()) / 1e6
    if (childExit) finish(`uavision exited early (${JSON.stringify(childExit)})`)
    else if (stoppedSince !== null && (bootUs() - stoppedSince) / 1e6 >= 2) finish('stopped for 2 s')
    else if (s >= WALL_LIMIT_S) finish(`time limit ${WALL_LIMIT_S} s`)
  }, 100)
})
