//! Fuzzing the CDR decoder: arbitrary bytes, and valid samples with bytes flipped or cut,
//! decode to a value or a typed error, never a panic; valid samples round-trip.

use esc_ros::cdr::*;
use proptest::prelude::*;

fn decode_all(bytes: &[u8]) {
    let _ = Twist::from_cdr(bytes);
    let _ = TwistStamped::from_cdr(bytes);
    let _ = Odometry::from_cdr(bytes);
    let _ = PoseStamped::from_cdr(bytes);
    let _ = Float32::from_cdr(bytes);
    let _ = Float64::from_cdr(bytes);
    let _ = Clock::from_cdr(bytes);
}

fn odometry(x: f64, y: f64, yaw: f64, frame: &str) -> Odometry {
    Odometry {
        header: Header::new(Time { sec: 3, nanosec: 4 }, frame),
        child_frame_id: "base_footprint".into(),
        pose: PoseWithCovariance {
            pose: Pose {
                position: Vector3 { x, y, z: 0.0 },
                orientation: Quaternion::from_yaw(yaw),
            },
            covariance: Covariance([0.5; 36]),
        },
        ..Odometry::default()
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..800)) {
        decode_all(&bytes);
        let mut with_header = vec![0, 1, 0, 0];
        with_header.extend_from_slice(&bytes);
        decode_all(&with_header);
    }

    #[test]
    fn corrupted_samples_never_panic(
        x in any::<f64>(), y in any::<f64>(), frame in "[a-z_]{0,12}",
        flips in proptest::collection::vec((any::<usize>(), any::<u8>()), 1..8),
        cut in any::<usize>(),
    ) {
        let mut samples = vec![
            odometry(x, y, 0.3, &frame).to_cdr(),
            TwistStamped { header: Header::new(Time::default(), &frame), twist: Twist::planar(x, y) }.to_cdr(),
            PoseStamped { header: Header::new(Time::default(), &frame), pose: Pose::default() }.to_cdr(),
        ];
        for s in &mut samples {
            for (at, b) in &flips {
                let n = s.len();
                s[at % n] = *b;
            }
            decode_all(s);
            let n = s.len();
            decode_all(&s[..cut % (n + 1)]);
        }
    }

    #[test]
    fn valid_samples_round_trip(x in -1e6f64..1e6, y in -1e6f64..1e6, frame in "[a-z_/]{0,20}") {
        let o = odometry(x, y, 1.0, &frame);
        prop_assert_eq!(Odometry::from_cdr(&o.to_cdr()).unwrap(), o);
        let t = Twist::planar(x, y);
        prop_assert_eq!(Twist::from_cdr(&t.to_cdr()).unwrap(), t);
        let f = Float32 { data: x as f32 };
        prop_assert_eq!(Float32::from_cdr(&f.to_cdr()).unwrap(), f);
    }
}
