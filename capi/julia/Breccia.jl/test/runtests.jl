# Tests of the Julia binding. Run with the library on the loader path or
#   BRECCIA_LIBRARY=/path/to/libbreccia.so julia --project=capi/julia/Breccia.jl -e 'using Pkg; Pkg.test()'
# (Julia is not part of the project's CI image: there, capi/tools/check_api.py
# --julia checks every ccall of src/Breccia.jl against the header instead.)
using Test
using Breccia

const SQUARE = [(0.0, 0.0), (0.1, 0.0), (0.1, 0.1), (0.0, 0.1)]

function small_world(; kw...)
    w = World(; dt=1e-5, gravity=(0.0, -9.81), kw...)
    add_material!(w)
    add_bond_strength!(w)
    add_box_walls!(w, -1.0, -1.0, 1.0, 1.0)
    add_polygon!(w, SQUARE)
    add_polygon!(w, [(x + 0.2, y) for (x, y) in SQUARE])
    add_base_particle!(w, [(2x - 0.5, 2y + 0.3) for (x, y) in SQUARE]; pieces=3, seed=4)
    w
end

@testset "Breccia" begin
    @testset "library" begin
        @test abi_version() == Breccia.ABI_VERSION
        @test occursin(r"^\d+\.\d+\.\d+", version())
        @test build_info().deterministic == 1
    end

    @testset "stale handles" begin
        a = small_world()
        stale = a.handle
        close(a)
        b = small_world()  # may take a's memory: the old handle stays dead
        @test Breccia.brc_world_is_valid(stale) == 0
        @test valid(b) && !valid(a)
        @test Breccia.brc_world_destroy(stale) == Breccia.BRC_INVALID_HANDLE
        out = Ref{Ptr{Cvoid}}(C_NULL)
        d = Breccia.defaults(Breccia.BrcWorldDef, Breccia.brc_world_def_default)
        @test Breccia.brc_world_create_abi(Int32(Breccia.ABI_VERSION + 1), Ref(d), out) == Breccia.BRC_INVALID_ARGUMENT
        @test out[] == C_NULL
        close(b)
    end

    @testset "errors" begin
        w = small_world()
        err = try
            add_polygon!(w, reverse(SQUARE))
            nothing
        catch e
            e
        end
        @test err isa BrcError && err.status == Breccia.BRC_INVALID_ARGUMENT
        @test occursin("brc_world_add_polygon", err.msg)
        @test_throws BrcError add_polygon!(w, SQUARE; material=9)
        @test_throws BrcError step!(w, -1)
        @test_throws BrcError set_positions!(w; x=[Inf])
        @test_throws BrcError load_checkpoint!(w, "/nonexistent-dir/x.brc")
        @test_throws BrcError protocol_status(w)
        close(w)
        close(w)  # idempotent
    end

    @testset "state" begin
        w = small_world()
        step!(w, 20)
        n = counts(w)
        @test n.step == 20
        b = bodies(w)
        @test length(b.x) == n.bodies
        @test b.vy[1] < 0
        @test body_properties(w).mass[1] ≈ 25.0
        xy, off = vertices(w)
        @test off[end] == size(xy, 2)
        @test length(contacts(w).i) == n.contacts
        @test length(wall_contacts(w).wall) == n.wall_contacts
        @test all(bonds(w).mode .== 0)
        @test length(walls(w)) == 4
        @test isempty(break_events(w))
        labels, nf = fragments(w)
        @test nf == 3 && length(labels) == n.bodies
        @test state_hash_hex(w) == string(state_hash(w); base=16, pad=16)
        @test check_time_step(w).dt_critical > 1e-5
        set_velocities!(w; vx=[1.0], first=1)
        @test bodies(w).vx[2] == 1.0
        set_config!(w; threads=2, damp_t=2.0)
        @test config(w).threads == 2
        set_wall!(w, 2; mode=:stress, target_stress=1e5)
        set_wall_servo!(w, 2; servo_alpha=0.2, max_speed=0.5)
        @test walls(w)[3].mode == 1
        close(w)
    end

    @testset "threads do not change the bits" begin
        a, b = small_world(threads=1), small_world(threads=3)
        step!(a, 40); step!(b, 40)
        @test state_hash(a) == state_hash(b)
    end

    @testset "files" begin
        mktempdir() do d
            w = small_world()
            step!(w, 10)
            p = joinpath(d, "a.brc")
            save_checkpoint(w, p)
            h = state_hash(w)
            img = checkpoint_bytes(w)
            step!(w, 5)
            load_checkpoint!(w, p)
            @test state_hash(w) == h
            step!(w, 5)
            load_checkpoint_bytes!(w, img)
            @test state_hash(w) == h
            r = joinpath(d, "run.brr")
            record_start!(w, r; hash_every=5, checkpoint_every=20)
            @test recording(w)
            step!(w, 30)
            record_stop!(w)
            res = replay(r)
            @test res.identical == 1
        end
    end

    @testset "protocol" begin
        toml = """
        name = "tiny"
        [campaign]
        series = ["B"]
        sigma3_mpa = [1.0]
        [generation]
        count = 10
        [compaction]
        min_steps = 100
        max_steps = 300
        [shear]
        strain_rate = 1.0
        final_strain = 0.005
        """
        s = Scenario(; toml=toml)
        @test tests(s) == [('B', 1.0e6)]
        t = test_world(s, 0)
        close(s)
        run_stage!(t)
        run_stage!(t)
        @test Breccia.STAGE[protocol_status(t).stage] == :done
        @test sample(t).axial_strain >= 0.005
        @test length(split(sample_csv(t), ',')) == length(split(sample_csv_header(), ','))
        close(t)
    end
end
