// eaae's run.mcap read by an independent reader, @mcap/core (pinned in package-lock.json): every
// record streamed with chunk CRCs checked, the summary through the indexed reader (its CRC
// checked), the data section's CRC against the Data End record, and the messages per channel
// against the run folder's own files. Run by ctest (label npm) with EAAE_CLI set.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32 } from "@foxglove/crc";
import { decompress as zstdDecompress } from "fzstd";

const cli = process.env.EAAE_CLI;
assert.ok(cli, "EAAE_CLI (the eaae binary) must be set");

const decompressHandlers = {
  zstd: (buffer, size) => {
    const out = zstdDecompress(buffer);
    assert.equal(BigInt(out.byteLength), size, "zstd chunk size");
    return out;
  },
};

// A short pillars run, once for every test: the run folder, then two exports of it.
const dir = fs.mkdtempSync(path.join(os.tmpdir(), "eaae-mcap-npm-"));
const run = path.join(dir, "run");
execFileSync(cli, ["run", "--world", "pillars", "--seed", "1", "--max-time", "20", "--no-picture",
  "--mcap", "--out", run], { stdio: "pipe" });
const plain = path.join(dir, "plain.mcap");
execFileSync(cli, ["export", run, "--mcap", plain, "--compression", "none"], { stdio: "pipe" });

function csvRows(file) {
  const lines = fs.readFileSync(file, "utf8").split("\n").filter((l) => l.length > 0);
  const names = lines[0].split(",");
  return lines.slice(1).map((l) => {
    const f = l.split(",").map(Number);
    return Object.fromEntries(names.map((n, k) => [n, f[k]]));
  });
}

// What the run's own files say each channel must hold.
function expectedCounts(folder) {
  const timeline = csvRows(path.join(folder, "timeline.csv"));
  const decisions = JSON.parse(fs.readFileSync(path.join(folder, "decisions.json"), "utf8"));
  const voxels = csvRows(path.join(folder, "voxels.csv"));
  const summary = JSON.parse(fs.readFileSync(path.join(folder, "summary.json"), "utf8"));
  const landings = (summary.sorties ?? []).filter((s) => s.landed_home).length;
  const n = timeline.length;
  const counts = {
    "/uav/pose": n,
    "/tf": n,
    "/power": n,
    "/uav/state": n,
    "/uav/path": new Set(timeline.map((r) => Math.floor(r.t))).size,
    "/decisions/candidates": decisions.length,
    "/events": decisions.length + landings + 1,
    "/map/occupied": new Set(voxels.map((v) => v.t)).size,
  };
  if ("soc" in timeline[0] || "voltage" in timeline[0]) counts["/battery"] = n;
  if ("wind_x" in timeline[0]) counts["/wind"] = n;
  return { counts, timeline, decisions };
}

// Every record in file order, chunks opened (their CRCs checked by the reader).
function streamAll(bytes) {
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true, includeChunks: true });
  reader.append(bytes);
  const records = [];
  for (let r; (r = reader.nextRecord()); ) records.push(r);
  assert.ok(reader.done(), "the stream reader reached the footer and closing magic");
  return records;
}

class FileReadable {
  constructor(bytes) { this.bytes = bytes; }
  async size() { return BigInt(this.bytes.byteLength); }
  async read(offset, length) {
    return this.bytes.subarray(Number(offset), Number(offset + length));
  }
}

async function check(file, compression) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const records = streamAll(bytes);
  const types = new Set(records.map((r) => r.type));
  for (const t of ["Header", "Schema", "Channel", "Message", "Chunk", "MessageIndex", "DataEnd",
    "ChunkIndex", "Statistics", "Metadata", "MetadataIndex", "SummaryOffset", "Footer"]) {
    assert.ok(types.has(t), `a ${t} record`);
  }
  for (const c of records.filter((r) => r.type === "Chunk")) {
    assert.equal(c.compression, compression);
  }
  // The data section's CRC: everything before the Data End record.
  const dataEnd = records.find((r) => r.type === "DataEnd");
  const footer = records.find((r) => r.type === "Footer");
  const dataEndAt = Number(footer.summaryStart) - (1 + 8 + 4);
  assert.equal(bytes[dataEndAt], 0x0f, "Data End right before the summary");
  assert.notEqual(dataEnd.dataSectionCrc, 0);
  assert.equal(crc32(bytes.subarray(0, dataEndAt)), dataEnd.dataSectionCrc, "data section CRC");

  const channels = new Map(records.filter((r) => r.type === "Channel").map((c) => [c.id, c]));
  const schemas = new Map(records.filter((r) => r.type === "Schema").map((s) => [s.id, s]));
  const counts = {};
  const poseTimes = [];
  for (const m of records.filter((r) => r.type === "Message")) {
    const ch = channels.get(m.channelId);
    assert.equal(ch.messageEncoding, "json");
    JSON.parse(new TextDecoder().decode(m.data));
    counts[ch.topic] = (counts[ch.topic] ?? 0) + 1;
    if (ch.topic === "/uav/pose") poseTimes.push(m.logTime);
  }
  const want = expectedCounts(run);
  assert.deepEqual(counts, want.counts, "messages per channel");
  // Each pose at its timeline row's mission time (ns from the epoch, 0), at 10 Hz: 100 ms apart
  // after the first sample (taken 1 ms in).
  poseTimes.forEach((t, i) =>
    assert.equal(t, BigInt(Math.round(want.timeline[i].t * 1000)) * 1000000n, `pose ${i}`));
  for (let i = 2; i < poseTimes.length; ++i) {
    assert.equal(poseTimes[i] - poseTimes[i - 1], 100000000n, `pose ${i} 100 ms after the last`);
  }
  const schemaOf = (topic) =>
    schemas.get([...channels.values()].find((c) => c.topic === topic).schemaId).name;
  assert.equal(schemaOf("/uav/pose"), "foxglove.PoseInFrame");
  assert.equal(schemaOf("/tf"), "foxglove.FrameTransforms");
  assert.equal(schemaOf("/uav/path"), "foxglove.SceneUpdate");
  assert.equal(schemaOf("/decisions/candidates"), "foxglove.SceneUpdate");
  assert.equal(schemaOf("/map/occupied"), "foxglove.PointCloud");
  assert.equal(schemaOf("/events"), "foxglove.Log");
  for (const s of schemas.values()) {
    assert.equal(s.encoding, "jsonschema");
    assert.equal(JSON.parse(new TextDecoder().decode(s.data)).title, s.name);
  }

  // The summary: statistics and indexes agree with the stream, messages read by index.
  const indexed = await McapIndexedReader.Initialize({
    readable: new FileReadable(bytes), decompressHandlers,
  });
  assert.equal(indexed.statistics.messageCount,
    BigInt(Object.values(counts).reduce((a, b) => a + b, 0)));
  assert.equal(indexed.chunkIndexes.length, records.filter((r) => r.type === "Chunk").length);
  const byIndex = {};
  for await (const m of indexed.readMessages({ validateCrcs: true })) {
    const topic = indexed.channelsById.get(m.channelId).topic;
    byIndex[topic] = (byIndex[topic] ?? 0) + 1;
  }
  assert.deepEqual(byIndex, want.counts, "messages per channel through the index");
  return { counts, bytes: bytes.byteLength };
}

test("run.mcap (zstd) reads whole in @mcap/core, counts as the run's files", async () => {
  const r = await check(path.join(run, "run.mcap"), "zstd");
  console.log(`run.mcap: ${r.bytes} bytes, ${JSON.stringify(r.counts)}`);
});

test("an uncompressed export reads the same", async () => {
  const r = await check(plain, "");
  const zstd = fs.statSync(path.join(run, "run.mcap")).size;
  console.log(`plain.mcap: ${r.bytes} bytes (zstd: ${zstd})`);
  assert.ok(zstd < r.bytes / 3, "zstd chunks at most a third of the plain size");
});

test("a truncated file is refused by @mcap/core too", () => {
  const bytes = new Uint8Array(fs.readFileSync(path.join(run, "run.mcap")));
  const reader = new McapStreamReader({ decompressHandlers });
  reader.append(bytes.subarray(0, Math.floor(bytes.byteLength / 2)));
  for (let r; (r = reader.nextRecord()); );
  assert.equal(reader.done(), false);
});

test.after(() => fs.rmSync(dir, { recursive: true, force: true }));
