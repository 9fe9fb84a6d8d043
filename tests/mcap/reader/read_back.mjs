// Reads an MCAP file written by heed back with @mcap/core (Foxglove's own TypeScript reader) and
// checks what a viewer relies on: both CRCs, the summary (schemas, channels, statistics, chunk
// indexes), a seek through the index, every message on every channel, and one decoded image.
//
//   node read_back.mjs FILE '{"frames": N, "right": true, "depth": true, "outputs": true,
//                             "ground_truth": true, "engaged": true}'
//
// Prints one line per check and "N passed, M failed"; exits 1 when any check failed.
import { readFileSync } from "node:fs";
import zlib from "node:zlib";

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import * as zstd from "@foxglove/wasm-zstd";

const [file, expectText] = process.argv.slice(2);
if (!file || !expectText) {
  console.error("usage: node read_back.mjs FILE EXPECTATIONS_JSON");
  process.exit(2);
}
const expect = JSON.parse(expectText);
let passed = 0;
let failed = 0;
function check(ok, what) {
  if (ok) passed++;
  else failed++;
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
}

await zstd.isLoaded;
const decompressHandlers = { zstd: (buffer, size) => zstd.decompress(buffer, Number(size)) };
const bytes = new Uint8Array(readFileSync(file));
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);

// --- The summary, through the index (what Foxglove reads first).
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const stats = reader.statistics;
check(stats !== undefined, "a Statistics record in the summary");
check(reader.header.library.startsWith("heed"), `header library "${reader.header.library}"`);

// CRCs, recomputed here with Node's zlib (independent of both writer and reader).
const footerStart = bytes.length - 8 - 29;
const summaryStart = Number(reader.footer.summaryStart);
check(
  zlib.crc32(bytes.subarray(summaryStart, footerStart + 9 + 16)) === reader.footer.summaryCrc,
  "summary CRC matches",
);
const dataEnd = Number(reader.dataEndOffset);
check(
  reader.dataSectionCrc !== undefined && zlib.crc32(bytes.subarray(0, dataEnd)) === reader.dataSectionCrc,
  "data section CRC matches",
);
check(
  [3, 4, 8, 11, 13].every((op) => reader.summaryOffsetsByOpcode.has(op)),
  "summary offsets for schemas, channels, chunk indexes, statistics, metadata index",
);

// Schemas: jsonschema, with the exact names, and the schema's own title agreeing.
const schemaByName = new Map();
for (const s of reader.schemasById.values()) {
  const text = new TextDecoder().decode(s.data);
  let parsed;
  try {
    parsed = JSON.parse(text);
  } catch {
    parsed = {};
  }
  check(s.encoding === "jsonschema" && parsed.title === s.name, `schema ${s.name}: jsonschema, titled so`);
  schemaByName.set(s.name, { id: s.id, parsed });
}
check(
  schemaByName.get("foxglove.CompressedImage")?.parsed.properties?.data?.contentEncoding === "base64",
  "CompressedImage's data is base64 (Foxglove decodes it to bytes)",
);
check(stats.schemaCount === reader.schemasById.size, `statistics: ${stats.schemaCount} schemas`);
check(stats.channelCount === reader.channelsById.size, `statistics: ${stats.channelCount} channels`);
check(stats.chunkCount === reader.chunkIndexes.length && stats.chunkCount > 0, `statistics: ${stats.chunkCount} chunks`);

const topicSchema = new Map();
const channelTopic = new Map();
for (const c of reader.channelsById.values()) {
  topicSchema.set(c.topic, reader.schemasById.get(c.schemaId)?.name);
  channelTopic.set(c.id, c.topic);
  check(c.messageEncoding === "json", `channel ${c.topic}: json`);
}

// Topics every frame has, with their schema.
const perFrame = {
  "/stereo/left/image/compressed": "foxglove.CompressedImage",
  "/stereo/left/camera_info": "foxglove.CameraCalibration",
  "/stereo/right/camera_info": "foxglove.CameraCalibration",
  "/tf": "foxglove.FrameTransforms",
  "/pantilt/state": "heed.PanTiltState",
};
if (expect.right) perFrame["/stereo/right/image/compressed"] = "foxglove.CompressedImage";
if (expect.depth) perFrame["/stereo/depth/image"] = "foxglove.RawImage";
if (expect.outputs) {
  Object.assign(perFrame, {
    "/heed/tracker/heads": "heed.HeadStates",
    "/heed/tracker/interest": "heed.Interest",
    "/heed/tracker/annotations": "foxglove.ImageAnnotations",
    "/pantilt/command": "heed.PanTiltCommand",
    "/humans/persons/tracked": "hri_msgs/IdsList",
    "/humans/faces/tracked": "hri_msgs/IdsList",
  });
}
if (expect.ground_truth) {
  perFrame["/heed/ground_truth/annotations"] = "foxglove.ImageAnnotations";
  perFrame["/heed/ground_truth/people"] = "heed.GroundTruth";
}
const countByTopic = new Map();
for (const [id, n] of stats.channelMessageCounts) countByTopic.set(channelTopic.get(id), Number(n));
for (const [topic, schema] of Object.entries(perFrame)) {
  check(topicSchema.get(topic) === schema, `${topic}: schema ${schema}`);
  check(countByTopic.get(topic) === expect.frames, `${topic}: ${countByTopic.get(topic)} messages (${expect.frames} frames)`);
}
for (const topic of topicSchema.keys()) {
  const known =
    topic in perFrame ||
    /^\/humans\/persons\/p\d+\/engagement_status$/.test(topic) ||
    /^\/humans\/faces\/f\d+\/roi$/.test(topic);
  check(known, `channel ${topic} is a documented topic`);
}

// --- Every record, streamed from the start with CRC checks (what a converter reads).
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(bytes);
const streamed = new Map();
let streamMessages = 0;
let chunks = 0;
for (let r; (r = stream.nextRecord()); ) {
  if (r.type === "Message") {
    streamMessages++;
    streamed.set(r.channelId, (streamed.get(r.channelId) ?? 0) + 1);
  }
  if (r.type === "Chunk") chunks++;
}
check(stream.done(), "the stream reader reached the footer and trailing magic");
check(streamMessages === Number(stats.messageCount), `streamed ${streamMessages} messages = statistics`);
check(
  [...stats.channelMessageCounts].every(([id, n]) => streamed.get(id) === Number(n)),
  "per-channel counts streamed = statistics",
);

// Chunk indexes point at chunks and their message indexes.
let indexOk = true;
for (const ci of reader.chunkIndexes) {
  const at = Number(ci.chunkStartOffset);
  indexOk &&= bytes[at] === 0x06 && Number(view.getBigUint64(at + 1, true)) + 9 === Number(ci.chunkLength);
  indexOk &&= ci.compression === "zstd";
  for (const off of ci.messageIndexOffsets.values()) indexOk &&= bytes[Number(off)] === 0x07;
}
check(indexOk, `${reader.chunkIndexes.length} chunk indexes point at zstd chunks and message indexes`);

// --- Every message through the index, decoded as JSON.
const decoder = new TextDecoder();
const all = [];
let jsonOk = true;
for await (const m of reader.readMessages()) {
  let value;
  try {
    value = JSON.parse(decoder.decode(m.data));
  } catch {
    jsonOk = false;
  }
  all.push({ topic: channelTopic.get(m.channelId), logTime: m.logTime, value });
}
check(jsonOk, "every message is JSON");
check(all.length === Number(stats.messageCount), `index read ${all.length} messages = statistics`);
let ordered = true;
for (let i = 1; i < all.length; i++) ordered &&= all[i - 1].logTime <= all[i].logTime;
check(ordered, "index read in log-time order");

// A seek: the /tf message of a middle frame, found through the chunk index alone.
const tf = all.filter((m) => m.topic === "/tf");
const middle = tf[Math.floor(tf.length / 2)].logTime;
const seeked = [];
for await (const m of reader.readMessages({ topics: ["/tf"], startTime: middle, endTime: middle })) seeked.push(m);
check(seeked.length === 1 && seeked[0].logTime === middle, `seek to t = ${middle} ns finds its one /tf message`);
const late = [];
for await (const m of reader.readMessages({ topics: ["/pantilt/state"], startTime: middle })) late.push(m);
check(late.length === tf.length - Math.floor(tf.length / 2), "a read from the middle returns the second half");

// Transforms: W -> P -> N -> L -> R, unit quaternions.
const frames0 = tf[0].value.transforms.map((t) => `${t.parent_frame_id}>${t.child_frame_id}`).join(" ");
check(frames0 === "W>P P>N N>L L>R", `frames ${frames0}`);
check(
  tf.every((m) => m.value.transforms.every((t) => Math.abs(Math.hypot(t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w) - 1) < 1e-9)),
  "every rotation is a unit quaternion",
);

// One image decoded: PNG signature, IHDR size = the calibration's, IDAT inflates to that size.
const calib = all.find((m) => m.topic === "/stereo/left/camera_info").value;
const image = all.find((m) => m.topic === "/stereo/left/image/compressed").value;
const png = Buffer.from(image.data, "base64");
const signature = png.subarray(0, 8).equals(Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]));
check(signature && image.format === "png" && image.frame_id === "L", "left image: PNG, frame L");
const width = png.readUInt32BE(16);
const height = png.readUInt32BE(20);
check(width === calib.width && height === calib.height, `left image ${width}x${height} = calibration`);
const channels = { 0: 1, 2: 3, 4: 2, 6: 4 }[png[25]];
const idat = [];
for (let at = 8; at < png.length; ) {
  const len = png.readUInt32BE(at);
  if (png.toString("latin1", at + 4, at + 8) === "IDAT") idat.push(png.subarray(at + 8, at + 8 + len));
  at += 12 + len;
}
const raw = zlib.inflateSync(Buffer.concat(idat));
check(png[24] === 8 && raw.length === height * (1 + width * channels), `left image decodes to ${raw.length} bytes`);

if (expect.depth) {
  const depth = all.find((m) => m.topic === "/stereo/depth/image").value;
  const data = Buffer.from(depth.data, "base64");
  let valid = 0;
  for (let i = 0; i < data.length; i += 2) valid += data.readUInt16LE(i) > 0 ? 1 : 0;
  check(
    depth.encoding === "16UC1" && data.length === depth.width * depth.height * 2 && depth.step === depth.width * 2,
    "depth: 16UC1, width x height x 2 bytes",
  );
  check(valid > 0, `depth: ${valid} valid pixels`);
}

if (expect.outputs) {
  // Engagement: legal transitions only, one message per frame the head is reported plus one
  // UNKNOWN each time it stops being reported (it may be reported again: a head kept but not
  // measured lately is hidden, and its id comes back once it is measured).
  const legal = {
    UNKNOWN: ["DISENGAGED"],
    DISENGAGED: ["ENGAGING"],
    ENGAGING: ["ENGAGED", "DISENGAGED"],
    ENGAGED: ["DISENGAGING"],
    DISENGAGING: ["ENGAGED", "DISENGAGED"],
  };
  const heads = all.filter((m) => m.topic === "/heed/tracker/heads");
  const framesWith = new Map();
  const gone = new Map();  // times a head reported in one frame is not in the next
  const interestedRun = new Map();
  let longestInterest = new Map();
  let before = new Set();
  for (const h of heads) {
    const now = new Set(h.value.heads.map((head) => head.id));
    for (const id of before) if (!now.has(id)) gone.set(id, (gone.get(id) ?? 0) + 1);
    before = now;
    for (const head of h.value.heads) framesWith.set(head.id, (framesWith.get(head.id) ?? 0) + 1);
    for (const id of framesWith.keys()) {
      const run = h.value.interested_id === id ? (interestedRun.get(id) ?? 0) + 1 : 0;
      interestedRun.set(id, run);
      longestInterest.set(id, Math.max(longestInterest.get(id) ?? 0, run));
    }
  }
  let engagementTopics = 0;
  for (const [id, n] of framesWith) {
    const topic = `/humans/persons/p${id}/engagement_status`;
    const levels = all.filter((m) => m.topic === topic).map((m) => m.value);
    engagementTopics++;
    const expected = n + (gone.get(id) ?? 0);
    let legalOnly = levels.length > 0 && levels[0].level_name === "DISENGAGED";
    for (let i = 1; i < levels.length; i++) {
      const a = levels[i - 1].level_name;
      const b = levels[i].level_name;
      legalOnly &&= a === b || b === "UNKNOWN" || legal[a].includes(b);
    }
    const numbered = levels.every(
      (l) => ["UNKNOWN", "DISENGAGED", "ENGAGING", "ENGAGED", "DISENGAGING"][l.level] === l.level_name,
    );
    check(levels.length === expected && legalOnly && numbered, `${topic}: ${levels.length} levels, legal transitions only`);
    if ((longestInterest.get(id) ?? 0) >= 3) {
      check(levels.some((l) => l.level_name === "ENGAGED"), `person p${id}, interested for 3+ frames, reaches ENGAGED`);
    }
  }
  check(engagementTopics > 0, `${engagementTopics} persons with an engagement topic`);
  if (expect.engaged) {
    check([...longestInterest.values()].some((n) => n >= 3), "someone is interested for 3+ frames");
  }
  const annotated = all.filter((m) => m.topic === "/heed/tracker/annotations");
  check(
    annotated.some((m) => m.value.points.length > 0 && m.value.texts.length > 0),
    "tracker annotations hold boxes and labels",
  );
}
if (expect.ground_truth) {
  const gt = all.filter((m) => m.topic === "/heed/ground_truth/annotations");
  check(gt.some((m) => m.value.points.length > 0), "ground-truth annotations hold boxes");
}

console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
