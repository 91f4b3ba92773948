// OMG IDL -> CDR decoder for the dashboard: reads the schema the bridge advertises with each channel
// (idl/fcs.idl) and decodes the channel's messages (plain CDR, XCDR1, as Fast DDS 2.9 writes them),
// so the page restates none of the message layouts. Covers what fcs.idl uses and a little more:
// modules, structs, enums, integer / floating / boolean / octet / char types, string<N>, fixed
// arrays, sequence<T[, N]>, annotations (ignored). tests/bridge/js checks it against
// @foxglove/omgidl-serialization on every message of a live run.

// 64-bit integers: a Number when it is exact (steps, counters), else the BigInt (command ids).
const SAFE = BigInt(Number.MAX_SAFE_INTEGER);
const int64 = (b) => (b <= SAFE && b >= -SAFE ? Number(b) : b);

const PRIMITIVES = {
  "boolean": { size: 1, read: (v, o) => v.getUint8(o) !== 0 },
  "octet": { size: 1, read: (v, o) => v.getUint8(o) },
  "char": { size: 1, read: (v, o) => String.fromCharCode(v.getUint8(o)) },
  "int8": { size: 1, read: (v, o) => v.getInt8(o) },
  "uint8": { size: 1, read: (v, o) => v.getUint8(o) },
  "short": { size: 2, read: (v, o, le) => v.getInt16(o, le) },
  "unsigned short": { size: 2, read: (v, o, le) => v.getUint16(o, le) },
  "long": { size: 4, read: (v, o, le) => v.getInt32(o, le) },
  "unsigned long": { size: 4, read: (v, o, le) => v.getUint32(o, le) },
  "long long": { size: 8, read: (v, o, le) => int64(v.getBigInt64(o, le)) },
  "unsigned long long": { size: 8, read: (v, o, le) => int64(v.getBigUint64(o, le)) },
  "float": { size: 4, read: (v, o, le) => v.getFloat32(o, le) },
  "double": { size: 8, read: (v, o, le) => v.getFloat64(o, le) },
};

function tokenize(text) {
  const src = text.replace(/\/\*[\s\S]*?\*\//g, " ").replace(/\/\/[^\n]*/g, " ");
  return src.match(/::|[A-Za-z_][A-Za-z0-9_]*|-?\d+|[{}();,<>\[\]=@:]/g) ?? [];
}

// Parses IDL text into { structs: Map(name -> [{name, type, dims}]), enums: Map(name -> [names]) },
// names fully qualified ("fcs::msg::AircraftState").
export function parseIdl(text) {
  const tokens = tokenize(text);
  let i = 0;
  const structs = new Map();
  const enums = new Map();
  const peek = () => tokens[i];
  const next = () => {
    if (i >= tokens.length) throw new Error("IDL: unexpected end");
    return tokens[i++];
  };
  const expect = (t) => {
    const got = next();
    if (got !== t) throw new Error(`IDL: expected '${t}', got '${got}' (token ${i})`);
  };
  const skipAnnotation = () => {
    next();  // '@'
    next();  // its name
    if (peek() === "(") {
      let depth = 0;
      do {
        const t = next();
        if (t === "(") depth++;
        if (t === ")") depth--;
      } while (depth > 0);
    }
  };
  const scopedName = () => {
    let name = next();
    while (peek() === "::") {
      next();
      name += "::" + next();
    }
    return name;
  };
  const typeSpec = () => {
    const first = next();
    if (first === "unsigned") {
      const second = next();
      if (second === "long" && peek() === "long") {
        next();
        return { kind: "primitive", name: "unsigned long long" };
      }
      return { kind: "primitive", name: `unsigned ${second}` };
    }
    if (first === "long" && peek() === "long") {
      next();
      return { kind: "primitive", name: "long long" };
    }
    if (first === "string") {
      let bound = 0;
      if (peek() === "<") {
        next();
        bound = Number(next());
        expect(">");
      }
      return { kind: "string", bound };
    }
    if (first === "sequence") {
      expect("<");
      const element = typeSpec();
      let bound = 0;
      if (peek() === ",") {
        next();
        bound = Number(next());
      }
      expect(">");
      return { kind: "sequence", element, bound };
    }
    if (PRIMITIVES[first]) return { kind: "primitive", name: first };
    i--;
    return { kind: "named", name: scopedName() };
  };
  const body = (scope) => {
    while (i < tokens.length && peek() !== "}") {
      const t = peek();
      if (t === "@") {
        skipAnnotation();
      } else if (t === "module") {
        next();
        const name = next();
        expect("{");
        body([...scope, name]);
        expect("}");
        expect(";");
      } else if (t === "struct") {
        next();
        const name = [...scope, next()].join("::");
        expect("{");
        const members = [];
        while (peek() !== "}") {
          while (peek() === "@") skipAnnotation();
          const type = typeSpec();
          for (;;) {
            const member = { name: next(), type, dims: [] };
            while (peek() === "[") {
              next();
              member.dims.push(Number(next()));
              expect("]");
            }
            members.push(member);
            if (peek() !== ",") break;
            next();
          }
          expect(";");
        }
        expect("}");
        expect(";");
        structs.set(name, { scope, members });
      } else if (t === "enum") {
        next();
        const name = [...scope, next()].join("::");
        expect("{");
        const values = [];
        let value = 0;
        while (peek() !== "}") {
          while (peek() === "@") skipAnnotation();
          const member = next();
          if (peek() === "=") {
            next();
            value = Number(next());
          }
          values[value++] = member;
          if (peek() === ",") next();
        }
        expect("}");
        expect(";");
        enums.set(name, { scope, values });
      } else {
        throw new Error(`IDL: unsupported '${t}' (token ${i})`);
      }
    }
  };
  body([]);
  if (i !== tokens.length) throw new Error(`IDL: unexpected '${peek()}' (token ${i})`);
  return { structs, enums };
}

// Resolves a (possibly relative) type name as IDL scoping does: innermost scope first.
function resolve(defs, name, scope) {
  for (let n = scope.length; n >= 0; --n) {
    const full = [...scope.slice(0, n), name].join("::");
    if (defs.structs.has(full)) return { kind: "struct", name: full };
    if (defs.enums.has(full)) return { kind: "enum", name: full };
  }
  throw new Error(`IDL: unknown type '${name}'`);
}

// A function (Uint8Array of a CDR payload, encapsulation header included) -> plain object of `root`.
// The type tree is resolved once, here: decoding a message only walks prebuilt field readers.
export function makeReader(defs, root) {
  if (!defs.structs.has(root)) throw new Error(`IDL: no struct '${root}'`);
  // Decoder state for one message: the bytes, their DataView, endianness, the read position.
  const st = { bytes: null, view: null, le: true, at: 4 };
  const align = (n) => {
    const rel = (st.at - 4) % n;
    if (rel !== 0) st.at += n - rel;
  };
  const need = (n) => {
    if (st.at + n > st.bytes.length) throw new Error(`CDR: ${n} bytes wanted at ${st.at}, the payload has ${st.bytes.length}`);
  };
  const u32 = () => {
    align(4);
    need(4);
    const v = st.view.getUint32(st.at, st.le);
    st.at += 4;
    return v;
  };
  const decoder = new TextDecoder();
  const compiled = new Map();  // struct name -> reader
  const compileType = (type, scope) => {
    if (type.kind === "primitive") {
      const p = PRIMITIVES[type.name];
      return () => {
        align(p.size);
        need(p.size);
        const v = p.read(st.view, st.at, st.le);
        st.at += p.size;
        return v;
      };
    }
    if (type.kind === "string") {
      return () => {
        const n = u32();
        need(n);
        const s = decoder.decode(st.bytes.subarray(st.at, st.at + Math.max(0, n - 1)));
        st.at += n;
        return s;
      };
    }
    if (type.kind === "sequence") {
      const element = compileType(type.element, scope);
      return () => {
        const n = u32();
        const out = [];
        for (let k = 0; k < n; ++k) out.push(element());
        return out;
      };
    }
    const r = resolve(defs, type.name, scope);
    if (r.kind === "enum") return u32;
    return (...args) => compileStruct(r.name)(...args);  // late: a struct may name one defined after it
  };
  const compileArray = (read, dims) => {
    if (dims.length === 0) return read;
    const inner = compileArray(read, dims.slice(1));
    const n = dims[0];
    return () => {
      const out = new Array(n);
      for (let k = 0; k < n; ++k) out[k] = inner();
      return out;
    };
  };
  const compileStruct = (name) => {
    let reader = compiled.get(name);
    if (reader) return reader;
    const s = defs.structs.get(name);
    const fields = [];
    reader = () => {
      const out = {};
      for (const [field, read] of fields) out[field] = read();
      return out;
    };
    compiled.set(name, reader);
    for (const m of s.members) fields.push([m.name, compileArray(compileType(m.type, s.scope), m.dims)]);
    return reader;
  };
  const readRoot = compileStruct(root);
  return (bytes) => {
    if (bytes.length < 4 || bytes[0] !== 0 || bytes[1] > 1) throw new Error("CDR: not plain CDR encapsulation");
    st.bytes = bytes;
    st.view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    st.le = bytes[1] === 1;
    st.at = 4;
    return readRoot();
  };
}

// The member names of an enum, by value: enumNames(defs, "fcs::msg::ServiceState")[2] === "SERVICE_RUNNING".
export function enumNames(defs, name) {
  const e = defs.enums.get(name);
  if (!e) throw new Error(`IDL: no enum '${name}'`);
  return e.values;
}
