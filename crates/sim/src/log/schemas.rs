//! JSON schemas of the log's messages.

use serde_json::{json, Value};

fn num() -> Value {
    json!({"type": "number"})
}

fn array(n: Option<usize>, what: &str) -> Value {
    match n {
        Some(n) => {
            json!({"type": "array", "items": num(), "minItems": n, "maxItems": n, "description": what})
        }
        None => json!({"type": "array", "items": num(), "description": what}),
    }
}

fn twist(what: &str) -> Value {
    array(Some(6), &format!("{what}, twist [v; w] linear first"))
}

fn wrench(what: &str) -> Value {
    array(Some(6), &format!("{what}, wrench [f; n] force first"))
}

fn quaternion() -> Value {
    json!({
        "title": "foxglove.Quaternion",
        "type": "object",
        "properties": {"x": num(), "y": num(), "z": num(), "w": num()},
        "required": ["x", "y", "z", "w"]
    })
}

fn pose(what: &str) -> Value {
    json!({
        "type": "object",
        "description": what,
        "properties": {"position": array(Some(3), "m"), "orientation": quaternion()},
        "required": ["position", "orientation"]
    })
}

fn object(title: &str, props: Value) -> Value {
    let required: Vec<String> = props
        .as_object()
        .map(|m| m.keys().cloned().collect())
        .unwrap_or_default();
    json!({"title": title, "type": "object", "properties": props, "required": required})
}

fn state(title: &str) -> Value {
    object(
        title,
        json!({
            "t": num(),
            "g_b": pose("spacecraft pose in the inertial frame"),
            "v_b": twist("spacecraft body twist"),
            "mu": twist("locked velocity"),
            "momentum_map": wrench("momentum map, inertial frame"),
            "q": array(None, "joint positions (rad)"),
            "qd": array(None, "joint velocities (rad/s)")
        }),
    )
}

fn vehicle() -> Value {
    json!({
        "type": ["object", "null"],
        "properties": {"pose": pose("vehicle flange {B} in the lab"), "twist": twist("body twist")}
    })
}

fn contact_side() -> Value {
    json!({
        "type": "object",
        "properties": {
            "wrench": wrench("external wrench at the tool, tool frame"),
            "active": {"type": "boolean"},
            "touching": {"type": "boolean"},
            "pushing": {"type": "boolean"},
            "depth": num(),
            "normal_force": num()
        }
    })
}

fn power_side(what: &str) -> Value {
    json!({
        "type": "object",
        "description": what,
        "properties": {
            "power": {"type": "number", "description": "power of the external wrench on the tool, F_e . V_e (W)"},
            "energy_exchanged": {"type": "number", "description": "its work over the periods before this one (J)"},
            "kinetic_energy": {"type": "number", "description": "kinetic energy of the orbital robot (J)"},
            "actuation_work": {"type": "number", "description": "work of the OBSW's actuation since the start (J)"},
            "energy_created": {"type": "number", "description": "kinetic_energy - its initial value - energy_exchanged - actuation_work (J)"}
        }
    })
}

fn frame_transforms() -> Value {
    let time = json!({
        "type": "object",
        "title": "time",
        "properties": {
            "sec": {"type": "integer", "minimum": 0},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}
        }
    });
    let vector3 = json!({
        "title": "foxglove.Vector3",
        "type": "object",
        "properties": {"x": num(), "y": num(), "z": num()},
        "required": ["x", "y", "z"]
    });
    let item = json!({
        "title": "foxglove.FrameTransform",
        "type": "object",
        "properties": {
            "timestamp": time,
            "parent_frame_id": {"type": "string"},
            "child_frame_id": {"type": "string"},
            "translation": vector3,
            "rotation": quaternion()
        },
        "required": ["timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"]
    });
    json!({
        "title": "foxglove.FrameTransforms",
        "type": "object",
        "properties": {"transforms": {"type": "array", "items": item}},
        "required": ["transforms"]
    })
}

/// The schema name and schema of a topic.
pub fn for_topic(topic: &str) -> (&'static str, Value) {
    match topic {
        "/orbital_state" => ("orbhls.OrbitalState", state("orbhls.OrbitalState")),
        "/reference_state" => ("orbhls.OrbitalState", state("orbhls.OrbitalState")),
        "/hls/passivity" => (
            "orbhls.Passivity",
            object(
                "orbhls.Passivity",
                json!({
                    "t": num(),
                    "observed": json!({"type": "number", "description": "energy the loop has dissipated since the start (J); negative when it created energy"}),
                    "kinetic_energy": json!({"type": "number", "description": "the orbital robot's kinetic energy (J)"}),
                    "port_work": json!({"type": "number", "description": "work of the OBSW and the external wrench (J)"}),
                    "damping": json!({"type": "number", "description": "the passivity controller's joint damping (1/s)"}),
                    "dissipation": json!({"type": "number", "description": "energy the damping dissipates in this period (J)"}),
                    "dissipated": json!({"type": "number", "description": "energy the damping has dissipated (J)"}),
                    "port_observed": json!({"type": "number", "description": "M3: energy the port between the simulated spacecraft and the vehicle has dissipated (J)"}),
                    "port_damping": json!({"type": "number", "description": "M3: damping of the locked momentum (1/s)"}),
                    "port_dissipated": json!({"type": "number", "description": "M3: energy the locked-momentum damping has dissipated (J)"})
                }),
            ),
        ),
        "/link/arm" => (
            "orbhls.LinkPeriod",
            object(
                "orbhls.LinkPeriod",
                json!({
                    "t": num(),
                    "seq": json!({"type": "integer", "description": "the facility's cycle"}),
                    "missed": json!({"type": "boolean", "description": "no reading came in time: the period was answered with the safe command"}),
                    "interval_us": json!({"type": "number", "description": "the reading's arrival after the previous one's (µs; 0 when missed)"}),
                    "answer_us": json!({"type": "number", "description": "from the reading's arrival to the answer (µs; 0 when missed)"})
                }),
            ),
        ),
        "/obsw_command" => (
            "orbhls.ObswCommand",
            object(
                "orbhls.ObswCommand",
                json!({"t": num(), "tau_hat": array(None, "N m"), "f_b_hat": wrench("spacecraft wrench in {B}")}),
            ),
        ),
        "/facility_command" => (
            "orbhls.FacilityCommand",
            object(
                "orbhls.FacilityCommand",
                json!({
                    "t": num(),
                    "tau": array(None, "arm torques (N m)"),
                    "vehicle_wrench": wrench("impedance vehicle wrench in {B}"),
                    "vehicle_pose": pose("admittance vehicle set-point"),
                    "vehicle_twist": twist("admittance vehicle set-point")
                }),
            ),
        ),
        "/measurement" => (
            "orbhls.Measurement",
            object(
                "orbhls.Measurement",
                json!({
                    "t": num(),
                    "q": array(None, "rad"),
                    "qd": array(None, "rad/s"),
                    "f_e": wrench("F/T wrench at the tool, tool frame"),
                    "vehicle": vehicle()
                }),
            ),
        ),
        "/contact" => (
            "orbhls.Contact",
            object(
                "orbhls.Contact",
                json!({"t": num(), "facility": contact_side(), "reference": contact_side()}),
            ),
        ),
        "/plant_state" => (
            "orbhls.PlantState",
            object(
                "orbhls.PlantState",
                json!({
                    "t": num(),
                    "q": array(None, "true joint positions (rad)"),
                    "qd": array(None, "true joint velocities (rad/s)"),
                    "vehicle": vehicle(),
                    "momentum_map": {"type": ["array", "null"], "items": num(), "description": "momentum map measured on the vehicle facility"}
                }),
            ),
        ),
        "/contact/power" => (
            "orbhls.ContactPower",
            object(
                "orbhls.ContactPower",
                json!({
                    "t": num(),
                    "hls": power_side("the HLS run: the facility's true contact, the HLS's orbital state"),
                    "reference": power_side("the reference run")
                }),
            ),
        ),
        _ => ("foxglove.FrameTransforms", frame_transforms()),
    }
}

/// The schema of a `/safety/fault` message.
pub fn fault() -> Value {
    let nullable = || json!({"type": ["number", "null"]});
    json!({
        "title": "orbhls.SafetyFault",
        "type": "object",
        "properties": {
            "t": num(),
            "quantity": {"type": "string", "description": "short name: q, qd, tau, momentum_jump, ..."},
            "index": {"type": ["integer", "null"], "description": "joint or axis, where relevant"},
            "value": nullable(),
            "limit": nullable(),
            "message": {"type": "string"}
        },
        "required": ["t", "quantity", "index", "value", "limit", "message"]
    })
}
