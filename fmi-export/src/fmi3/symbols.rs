//! [`export_fmu3!`](crate::export_fmu3): every function of `fmi3Functions.h` under its `fmi3*`
//! name, each checked at compile time against its type in `fmi-abi`.

/// Gives every FMI 3.0 function its `fmi3*` symbol for the model type `$model`: the
/// Co-Simulation ones through [`crate::fmi3::exports`], and those of the other interface types
/// and optional capabilities as fmi3Error (NULL for the instantiation functions) with a message,
/// since FMI 3.0.1 asks a binary for all of them. Only these symbols are exported by the cdylib.
#[macro_export]
macro_rules! export_fmu3 {
    ($model:ty) => {
        mod fmi3_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
            use super::*;
            use ::std::ffi::c_char;
            use $crate::fmi3::exports as e;
            use $crate::fmi_abi::fmi3::*;
            use $crate::state_machine::Call;
            type M = $model;
            type Vr = *const fmi3ValueReference;

            const NO_ME: &str = "a Model Exchange function; this FMU is Co-Simulation only";
            const NO_CLOCKS: &str = "the FMU has no clocks";
            const NO_EVENT_MODE: &str = "the FMU has no Event Mode (hasEventMode=\"false\"); \
                it handles its events inside fmi3DoStep";

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                e::get_version()
            }

            // SAFETY (every function below): the arguments are forwarded unchanged, so the
            // caller's obligations are exactly those the FMI 3.0 standard states for the call.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: fmi3Instance,
                on: fmi3Boolean,
                n: usize,
                categories: *const fmi3String,
            ) -> fmi3Status {
                unsafe { e::set_debug_logging::<M>(c, on, n, categories) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                name: fmi3String,
                _token: fmi3String,
                _resources: fmi3String,
                _visible: fmi3Boolean,
                _logging: fmi3Boolean,
                environment: fmi3InstanceEnvironment,
                log: Option<fmi3LogMessageCallback>,
            ) -> fmi3Instance {
                unsafe {
                    e::instantiate_other::<M>(
                        "fmi3InstantiateModelExchange",
                        "Model Exchange",
                        name,
                        environment,
                        log,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: fmi3String,
                token: fmi3String,
                resources: fmi3String,
                visible: fmi3Boolean,
                logging: fmi3Boolean,
                event_mode_used: fmi3Boolean,
                early_return_allowed: fmi3Boolean,
                required: Vr,
                n_required: usize,
                environment: fmi3InstanceEnvironment,
                log: Option<fmi3LogMessageCallback>,
                intermediate: Option<fmi3IntermediateUpdateCallback>,
            ) -> fmi3Instance {
                unsafe {
                    e::instantiate_co_simulation::<M>(
                        name,
                        token,
                        resources,
                        visible,
                        logging,
                        event_mode_used,
                        early_return_allowed,
                        required,
                        n_required,
                        environment,
                        log,
                        intermediate,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: fmi3String,
                _token: fmi3String,
                _resources: fmi3String,
                _visible: fmi3Boolean,
                _logging: fmi3Boolean,
                environment: fmi3InstanceEnvironment,
                log: Option<fmi3LogMessageCallback>,
                _clock_update: Option<fmi3ClockUpdateCallback>,
                _lock: Option<fmi3LockPreemptionCallback>,
                _unlock: Option<fmi3UnlockPreemptionCallback>,
            ) -> fmi3Instance {
                unsafe {
                    e::instantiate_other::<M>(
                        "fmi3InstantiateScheduledExecution",
                        "Scheduled Execution",
                        name,
                        environment,
                        log,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                unsafe { e::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: fmi3Instance,
                tol_defined: fmi3Boolean,
                tol: fmi3Float64,
                start: fmi3Float64,
                stop_defined: fmi3Boolean,
                stop: fmi3Float64,
            ) -> fmi3Status {
                unsafe {
                    e::enter_initialization_mode::<M>(c, tol_defined, tol, start, stop_defined, stop)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
                unsafe { e::simple::<M>(c, Call::ExitInitializationMode) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: fmi3Instance) -> fmi3Status {
                unsafe { e::not_applicable::<M>(c, "fmi3EnterEventMode", NO_EVENT_MODE) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
                unsafe { e::simple::<M>(c, Call::Terminate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
                unsafe { e::simple::<M>(c, Call::Reset) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: fmi3Instance, vr: Vr, n: usize, v: *mut fmi3Float64, nv: usize,
            ) -> fmi3Status {
                unsafe { e::get_float64::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: fmi3Instance, vr: Vr, n: usize, v: *const fmi3Float64, nv: usize,
            ) -> fmi3Status {
                unsafe { e::set_float64::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: fmi3Instance, vr: Vr, n: usize, v: *mut fmi3Int32, nv: usize,
            ) -> fmi3Status {
                unsafe { e::get_int32::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: fmi3Instance, vr: Vr, n: usize, v: *const fmi3Int32, nv: usize,
            ) -> fmi3Status {
                unsafe { e::set_int32::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt64(
                c: fmi3Instance, vr: Vr, n: usize, v: *mut fmi3Int64, nv: usize,
            ) -> fmi3Status {
                unsafe { e::get_int64::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt64(
                c: fmi3Instance, vr: Vr, n: usize, v: *const fmi3Int64, nv: usize,
            ) -> fmi3Status {
                unsafe { e::set_int64::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: fmi3Instance, vr: Vr, n: usize, v: *mut fmi3Boolean, nv: usize,
            ) -> fmi3Status {
                unsafe { e::get_boolean::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: fmi3Instance, vr: Vr, n: usize, v: *const fmi3Boolean, nv: usize,
            ) -> fmi3Status {
                unsafe { e::set_boolean::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetString(
                c: fmi3Instance, vr: Vr, n: usize, v: *mut fmi3String, nv: usize,
            ) -> fmi3Status {
                unsafe { e::get_string::<M>(c, vr, n, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetString(
                c: fmi3Instance, vr: Vr, n: usize, v: *const fmi3String, nv: usize,
            ) -> fmi3Status {
                unsafe { e::set_string::<M>(c, vr, n, v, nv) }
            }

            $crate::__fmi3_no_variables!(fmi3GetFloat32, fmi3SetFloat32, fmi3Float32, "Float32");
            $crate::__fmi3_no_variables!(fmi3GetInt8, fmi3SetInt8, fmi3Int8, "Int8");
            $crate::__fmi3_no_variables!(fmi3GetUInt8, fmi3SetUInt8, fmi3UInt8, "UInt8");
            $crate::__fmi3_no_variables!(fmi3GetInt16, fmi3SetInt16, fmi3Int16, "Int16");
            $crate::__fmi3_no_variables!(fmi3GetUInt16, fmi3SetUInt16, fmi3UInt16, "UInt16");
            $crate::__fmi3_no_variables!(fmi3GetUInt32, fmi3SetUInt32, fmi3UInt32, "UInt32");
            $crate::__fmi3_no_variables!(fmi3GetUInt64, fmi3SetUInt64, fmi3UInt64, "UInt64");

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: fmi3Instance, vr: Vr, n: usize, _sizes: *mut usize, _v: *mut fmi3Binary,
                _nv: usize,
            ) -> fmi3Status {
                unsafe { e::no_variables_of::<M>(c, Call::Get, "Binary", vr, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: fmi3Instance, vr: Vr, n: usize, _sizes: *const usize, _v: *const fmi3Binary,
                _nv: usize,
            ) -> fmi3Status {
                unsafe { e::no_variables_of::<M>(c, Call::Set, "Binary", vr, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetClock(
                c: fmi3Instance, _vr: Vr, _n: usize, _v: *mut fmi3Clock,
            ) -> fmi3Status {
                unsafe { e::not_applicable::<M>(c, "fmi3GetClock", NO_CLOCKS) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetClock(
                c: fmi3Instance, _vr: Vr, _n: usize, _v: *const fmi3Clock,
            ) -> fmi3Status {
                unsafe { e::not_applicable::<M>(c, "fmi3SetClock", NO_CLOCKS) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                c: fmi3Instance, _vr: fmi3ValueReference, _n: *mut usize,
            ) -> fmi3Status {
                unsafe {
                    e::not_applicable::<M>(
                        c,
                        "fmi3GetNumberOfVariableDependencies",
                        "providesPerElementDependencies is false: the dependencies are those of \
                         the ModelStructure",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                c: fmi3Instance, _dependent: fmi3ValueReference, _elements: *mut usize,
                _independents: *mut fmi3ValueReference, _independent_elements: *mut usize,
                _kinds: *mut fmi3DependencyKind, _n: usize,
            ) -> fmi3Status {
                unsafe {
                    e::not_applicable::<M>(
                        c,
                        "fmi3GetVariableDependencies",
                        "providesPerElementDependencies is false: the dependencies are those of \
                         the ModelStructure",
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFMUState(
                c: fmi3Instance, state: *mut fmi3FMUState,
            ) -> fmi3Status {
                unsafe { e::get_fmu_state::<M>(c, state) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFMUState(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
                unsafe { e::set_fmu_state::<M>(c, state) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                c: fmi3Instance, state: *mut fmi3FMUState,
            ) -> fmi3Status {
                unsafe { e::free_fmu_state::<M>(c, state) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: fmi3Instance, state: fmi3FMUState, size: *mut usize,
            ) -> fmi3Status {
                unsafe { e::serialized_fmu_state_size::<M>(c, state, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: fmi3Instance, state: fmi3FMUState, bytes: *mut fmi3Byte, size: usize,
            ) -> fmi3Status {
                unsafe { e::serialize_fmu_state::<M>(c, state, bytes, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: fmi3Instance, bytes: *const fmi3Byte, size: usize, state: *mut fmi3FMUState,
            ) -> fmi3Status {
                unsafe { e::deserialize_fmu_state::<M>(c, bytes, size, state) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: fmi3Instance, unknowns: Vr, n_unknowns: usize, knowns: Vr, n_knowns: usize,
                seed: *const fmi3Float64, n_seed: usize, sensitivity: *mut fmi3Float64,
                n_sensitivity: usize,
            ) -> fmi3Status {
                unsafe {
                    e::get_directional_derivative::<M>(
                        c, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity,
                        n_sensitivity,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: fmi3Instance, _unknowns: Vr, _n_unknowns: usize, _knowns: Vr,
                _n_knowns: usize, _seed: *const fmi3Float64, _n_seed: usize,
                _sensitivity: *mut fmi3Float64, _n_sensitivity: usize,
            ) -> fmi3Status {
                unsafe {
                    e::not_applicable::<M>(
                        c,
                        "fmi3GetAdjointDerivative",
                        "providesAdjointDerivatives is false",
                    )
                }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3Status {
                unsafe {
                    e::not_applicable::<M>(
                        c,
                        "fmi3EnterConfigurationMode",
                        "the FMU has no structural parameters",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: fmi3Instance) -> fmi3Status {
                unsafe {
                    e::not_applicable::<M>(
                        c,
                        "fmi3ExitConfigurationMode",
                        "the FMU has no structural parameters",
                    )
                }
            }

            $crate::__fmi3_clock_function!(fmi3GetIntervalDecimal(vr: Vr, n: usize, intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier));
            $crate::__fmi3_clock_function!(fmi3GetIntervalFraction(vr: Vr, n: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64, qualifiers: *mut fmi3IntervalQualifier));
            $crate::__fmi3_clock_function!(fmi3GetShiftDecimal(vr: Vr, n: usize, shifts: *mut fmi3Float64));
            $crate::__fmi3_clock_function!(fmi3GetShiftFraction(vr: Vr, n: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64));
            $crate::__fmi3_clock_function!(fmi3SetIntervalDecimal(vr: Vr, n: usize, intervals: *const fmi3Float64));
            $crate::__fmi3_clock_function!(fmi3SetIntervalFraction(vr: Vr, n: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64));
            $crate::__fmi3_clock_function!(fmi3SetShiftDecimal(vr: Vr, n: usize, shifts: *const fmi3Float64));
            $crate::__fmi3_clock_function!(fmi3SetShiftFraction(vr: Vr, n: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64));

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: fmi3Instance) -> fmi3Status {
                unsafe {
                    e::not_applicable::<M>(
                        c,
                        "fmi3EvaluateDiscreteStates",
                        "providesEvaluateDiscreteStates is false",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: fmi3Instance, _need_update: *mut fmi3Boolean, _terminate: *mut fmi3Boolean,
                _nominals_changed: *mut fmi3Boolean, _values_changed: *mut fmi3Boolean,
                _next_defined: *mut fmi3Boolean, _next: *mut fmi3Float64,
            ) -> fmi3Status {
                unsafe { e::not_applicable::<M>(c, "fmi3UpdateDiscreteStates", NO_EVENT_MODE) }
            }

            $crate::__fmi3_model_exchange!(fmi3EnterContinuousTimeMode());
            $crate::__fmi3_model_exchange!(fmi3CompletedIntegratorStep(no_prior: fmi3Boolean, enter_event_mode: *mut fmi3Boolean, terminate: *mut fmi3Boolean));
            $crate::__fmi3_model_exchange!(fmi3SetTime(time: fmi3Float64));
            $crate::__fmi3_model_exchange!(fmi3SetContinuousStates(states: *const fmi3Float64, n: usize));
            $crate::__fmi3_model_exchange!(fmi3GetContinuousStateDerivatives(derivatives: *mut fmi3Float64, n: usize));
            $crate::__fmi3_model_exchange!(fmi3GetEventIndicators(indicators: *mut fmi3Float64, n: usize));
            $crate::__fmi3_model_exchange!(fmi3GetContinuousStates(states: *mut fmi3Float64, n: usize));
            $crate::__fmi3_model_exchange!(fmi3GetNominalsOfContinuousStates(nominals: *mut fmi3Float64, n: usize));
            $crate::__fmi3_model_exchange!(fmi3GetNumberOfEventIndicators(n: *mut usize));
            $crate::__fmi3_model_exchange!(fmi3GetNumberOfContinuousStates(n: *mut usize));

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3Status {
                unsafe { e::not_applicable::<M>(c, "fmi3EnterStepMode", NO_EVENT_MODE) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                c: fmi3Instance, vr: Vr, n: usize, orders: *const fmi3Int32,
                v: *mut fmi3Float64, nv: usize,
            ) -> fmi3Status {
                unsafe { e::get_output_derivatives::<M>(c, vr, n, orders, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                c: fmi3Instance, time: fmi3Float64, step: fmi3Float64, no_prior: fmi3Boolean,
                event_handling_needed: *mut fmi3Boolean, terminate: *mut fmi3Boolean,
                early_return: *mut fmi3Boolean, last_successful_time: *mut fmi3Float64,
            ) -> fmi3Status {
                unsafe {
                    e::do_step::<M>(
                        c, time, step, no_prior, event_handling_needed, terminate, early_return,
                        last_successful_time,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                c: fmi3Instance, _clock: fmi3ValueReference, _time: fmi3Float64,
            ) -> fmi3Status {
                unsafe {
                    e::not_applicable::<M>(
                        c,
                        "fmi3ActivateModelPartition",
                        "a Scheduled Execution function; this FMU is Co-Simulation only",
                    )
                }
            }

            /// Every function above has the type the standard gives it.
            const _: () = {
                let _: fmi3GetVersionTYPE = fmi3GetVersion;
                let _: fmi3SetDebugLoggingTYPE = fmi3SetDebugLogging;
                let _: fmi3InstantiateModelExchangeTYPE = fmi3InstantiateModelExchange;
                let _: fmi3InstantiateCoSimulationTYPE = fmi3InstantiateCoSimulation;
                let _: fmi3InstantiateScheduledExecutionTYPE = fmi3InstantiateScheduledExecution;
                let _: fmi3FreeInstanceTYPE = fmi3FreeInstance;
                let _: fmi3EnterInitializationModeTYPE = fmi3EnterInitializationMode;
                let _: fmi3ExitInitializationModeTYPE = fmi3ExitInitializationMode;
                let _: fmi3EnterEventModeTYPE = fmi3EnterEventMode;
                let _: fmi3TerminateTYPE = fmi3Terminate;
                let _: fmi3ResetTYPE = fmi3Reset;
                let _: fmi3GetFloat32TYPE = fmi3GetFloat32;
                let _: fmi3GetFloat64TYPE = fmi3GetFloat64;
                let _: fmi3GetInt8TYPE = fmi3GetInt8;
                let _: fmi3GetUInt8TYPE = fmi3GetUInt8;
                let _: fmi3GetInt16TYPE = fmi3GetInt16;
                let _: fmi3GetUInt16TYPE = fmi3GetUInt16;
                let _: fmi3GetInt32TYPE = fmi3GetInt32;
                let _: fmi3GetUInt32TYPE = fmi3GetUInt32;
                let _: fmi3GetInt64TYPE = fmi3GetInt64;
                let _: fmi3GetUInt64TYPE = fmi3GetUInt64;
                let _: fmi3GetBooleanTYPE = fmi3GetBoolean;
                let _: fmi3GetStringTYPE = fmi3GetString;
                let _: fmi3GetBinaryTYPE = fmi3GetBinary;
                let _: fmi3GetClockTYPE = fmi3GetClock;
                let _: fmi3SetFloat32TYPE = fmi3SetFloat32;
                let _: fmi3SetFloat64TYPE = fmi3SetFloat64;
                let _: fmi3SetInt8TYPE = fmi3SetInt8;
                let _: fmi3SetUInt8TYPE = fmi3SetUInt8;
                let _: fmi3SetInt16TYPE = fmi3SetInt16;
                let _: fmi3SetUInt16TYPE = fmi3SetUInt16;
                let _: fmi3SetInt32TYPE = fmi3SetInt32;
                let _: fmi3SetUInt32TYPE = fmi3SetUInt32;
                let _: fmi3SetInt64TYPE = fmi3SetInt64;
                let _: fmi3SetUInt64TYPE = fmi3SetUInt64;
                let _: fmi3SetBooleanTYPE = fmi3SetBoolean;
                let _: fmi3SetStringTYPE = fmi3SetString;
                let _: fmi3SetBinaryTYPE = fmi3SetBinary;
                let _: fmi3SetClockTYPE = fmi3SetClock;
                let _: fmi3GetNumberOfVariableDependenciesTYPE = fmi3GetNumberOfVariableDependencies;
                let _: fmi3GetVariableDependenciesTYPE = fmi3GetVariableDependencies;
                let _: fmi3GetFMUStateTYPE = fmi3GetFMUState;
                let _: fmi3SetFMUStateTYPE = fmi3SetFMUState;
                let _: fmi3FreeFMUStateTYPE = fmi3FreeFMUState;
                let _: fmi3SerializedFMUStateSizeTYPE = fmi3SerializedFMUStateSize;
                let _: fmi3SerializeFMUStateTYPE = fmi3SerializeFMUState;
                let _: fmi3DeserializeFMUStateTYPE = fmi3DeserializeFMUState;
                let _: fmi3GetDirectionalDerivativeTYPE = fmi3GetDirectionalDerivative;
                let _: fmi3GetAdjointDerivativeTYPE = fmi3GetAdjointDerivative;
                let _: fmi3EnterConfigurationModeTYPE = fmi3EnterConfigurationMode;
                let _: fmi3ExitConfigurationModeTYPE = fmi3ExitConfigurationMode;
                let _: fmi3GetIntervalDecimalTYPE = fmi3GetIntervalDecimal;
                let _: fmi3GetIntervalFractionTYPE = fmi3GetIntervalFraction;
                let _: fmi3GetShiftDecimalTYPE = fmi3GetShiftDecimal;
                let _: fmi3GetShiftFractionTYPE = fmi3GetShiftFraction;
                let _: fmi3SetIntervalDecimalTYPE = fmi3SetIntervalDecimal;
                let _: fmi3SetIntervalFractionTYPE = fmi3SetIntervalFraction;
                let _: fmi3SetShiftDecimalTYPE = fmi3SetShiftDecimal;
                let _: fmi3SetShiftFractionTYPE = fmi3SetShiftFraction;
                let _: fmi3EvaluateDiscreteStatesTYPE = fmi3EvaluateDiscreteStates;
                let _: fmi3UpdateDiscreteStatesTYPE = fmi3UpdateDiscreteStates;
                let _: fmi3EnterContinuousTimeModeTYPE = fmi3EnterContinuousTimeMode;
                let _: fmi3CompletedIntegratorStepTYPE = fmi3CompletedIntegratorStep;
                let _: fmi3SetTimeTYPE = fmi3SetTime;
                let _: fmi3SetContinuousStatesTYPE = fmi3SetContinuousStates;
                let _: fmi3GetContinuousStateDerivativesTYPE = fmi3GetContinuousStateDerivatives;
                let _: fmi3GetEventIndicatorsTYPE = fmi3GetEventIndicators;
                let _: fmi3GetContinuousStatesTYPE = fmi3GetContinuousStates;
                let _: fmi3GetNominalsOfContinuousStatesTYPE = fmi3GetNominalsOfContinuousStates;
                let _: fmi3GetNumberOfEventIndicatorsTYPE = fmi3GetNumberOfEventIndicators;
                let _: fmi3GetNumberOfContinuousStatesTYPE = fmi3GetNumberOfContinuousStates;
                let _: fmi3EnterStepModeTYPE = fmi3EnterStepMode;
                let _: fmi3GetOutputDerivativesTYPE = fmi3GetOutputDerivatives;
                let _: fmi3DoStepTYPE = fmi3DoStep;
                let _: fmi3ActivateModelPartitionTYPE = fmi3ActivateModelPartition;
            };
        }
    };
}

/// The getters and setters of the types the model has no variables of: a helper of `export_fmu3!`, expanded inside its module (it names `M`,
/// `e`, `Call`, `Vr` and the messages there).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_variables {
    ($get:ident, $set:ident, $t:ty, $name:literal) => {
        // SAFETY: as in `export_fmu3!`: the arguments are forwarded unchanged.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            c: fmi3Instance,
            vr: Vr,
            n: usize,
            _v: *mut $t,
            _nv: usize,
        ) -> fmi3Status {
            unsafe { e::no_variables_of::<M>(c, Call::Get, $name, vr, n) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            c: fmi3Instance,
            vr: Vr,
            n: usize,
            _v: *const $t,
            _nv: usize,
        ) -> fmi3Status {
            unsafe { e::no_variables_of::<M>(c, Call::Set, $name, vr, n) }
        }
    };
}

/// The clock interval and shift functions: a helper of `export_fmu3!`, expanded inside its module (it names `M`,
/// `e`, `Call`, `Vr` and the messages there).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_clock_function {
    ($name:ident ( $($arg:ident : $t:ty),* )) => {
        // SAFETY: as in `export_fmu3!`: nothing but the instance is used, and it is checked.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: fmi3Instance, $($arg: $t),*) -> fmi3Status {
            let _ = ($($arg,)*);
            unsafe { e::not_applicable::<M>(c, stringify!($name), NO_CLOCKS) }
        }
    };
}

/// The Model Exchange functions: a helper of `export_fmu3!`, expanded inside its module (it names `M`,
/// `e`, `Call`, `Vr` and the messages there).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_model_exchange {
    ($name:ident ( $($arg:ident : $t:ty),* )) => {
        // SAFETY: as in `export_fmu3!`: nothing but the instance is used, and it is checked.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: fmi3Instance, $($arg: $t),*) -> fmi3Status {
            let _ = ($($arg,)*);
            unsafe { e::not_applicable::<M>(c, stringify!($name), NO_ME) }
        }
    };
}
