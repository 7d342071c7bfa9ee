<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <SegmentQueryVolumeRepresentationProxy name="SegmentQueryVolumeRepresentation"
      class="vtkSegmentQueryVolumeRepresentation"
      processes="client|renderserver|dataserver"
      base_proxygroup="representations"
      base_proxyname="UnstructuredGridVolumeRepresentation">
      <Documentation>
        ParaView's unstructured-grid volume representation rendered by vtkSegmentQueryVolumeMapper
        (ray-guided segment query): the same color map, opacity editor, redistribution and
        ordered compositing as the Volume representation.
      </Documentation>
      <IntVectorProperty name="SegmentQueryMethod" label="Traversal Method"
        command="SetTraversalMethod" number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Segment Query"/>
          <Entry value="1" text="Point Query"/>
          <Entry value="2" text="Hybrid"/>
        </EnumerationDomain>
        <Documentation>Segment query: one ray query per cell crossed. Point query: one per
          sample (the baseline). Hybrid: segment query where needed, else a walk from cell to
          cell through the exit faces.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SegmentQueryBackend" label="Backend"
        command="SetBackend" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Auto"/>
          <Entry value="1" text="Embree (CPU)"/>
          <Entry value="2" text="Vulkan"/>
        </EnumerationDomain>
        <Documentation>Auto: Vulkan on a GPU with ray tracing, else Embree.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SegmentQuerySampleDistance" label="Sample Distance"
        command="SetSampleDistance" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Distance between samples in the data's units; 0: Sample Distance Factor
          times the mean cell size. With adaptive sampling, the minimum step.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SegmentQuerySampleDistanceFactor" label="Sample Distance Factor"
        command="SetAutomaticSampleDistanceFactor" number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0.0001" max="10000"/>
        <Documentation>The automatic sample distance in mean cell sizes.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SegmentQuerySampling" label="Sampling"
        command="SetSampling" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Fixed"/>
          <Entry value="1" text="Adaptive"/>
        </EnumerationDomain>
        <Documentation>Adaptive: macrocells take 1 to 8 times the sample distance and skip
          empty space.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SegmentQueryIntegration" label="Integration"
        command="SetIntegration" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Sampled"/>
          <Entry value="1" text="Exact"/>
        </EnumerationDomain>
        <Documentation>Exact: each cell's segment integrated in closed form (segment query,
          fixed sampling).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SegmentQueryJittering" label="Jittering"
        command="SetUseJittering" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Shift each pixel's samples by its own fraction of the sample distance (a
          fixed pattern, the same every frame), so that slices of samples show no bands. Sampled
          integration only.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SegmentQueryCountImage" label="Query Count Image"
        command="SetGenerateQueryCountImage" number_of_elements="1" default_values="0"
        panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Also compute the number of queries of each pixel's ray.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SegmentQueryEarlyTermination" label="Early Ray Termination"
        command="SetEarlyRayTerminationOpacity" number_of_elements="1" default_values="0.99"
        panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.01" max="1"/>
      </DoubleVectorProperty>
      <StringVectorProperty name="SegmentQueryVulkanDevice" label="Vulkan Device"
        command="SetVulkanDevice" number_of_elements="1" default_values=""
        panel_visibility="advanced">
        <Documentation>Index or part of the name of the Vulkan device; empty: the first GPU
          with ray tracing, else lavapipe.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="SegmentQueryThreads" label="CPU Threads"
        command="SetNumberOfThreads" number_of_elements="1" default_values="0"
        panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Embree worker threads; 0: VTK's setting (VTK_SMP_MAX_THREADS, or
          every thread ParaView may run on).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="SegmentQueryStatistics" command="GetSegmentQueryStatistics"
        information_only="1" number_of_elements="1" panel_visibility="never">
        <SimpleStringInformationHelper/>
        <Documentation>The last frame's statistics as JSON (the mapper's, with
          geometry_builds and input_cells), fetched from the render server (rank 0's in
          MPI).</Documentation>
      </StringVectorProperty>
    </SegmentQueryVolumeRepresentationProxy>

    <Extension name="UnstructuredGridRepresentation">
      <Documentation>Adds "Segment Query Volume" to the representations of unstructured grids.</Documentation>
      <RepresentationType subproxy="SegmentQueryVolumeRepresentation" text="Segment Query Volume"/>
      <SubProxy>
        <Proxy name="SegmentQueryVolumeRepresentation" proxygroup="representations"
          proxyname="SegmentQueryVolumeRepresentation"/>
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
          <Exception name="Representation"/>
          <Exception name="SelectMapper"/>
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Segment Query">
            <Property name="SegmentQueryMethod"/>
            <Property name="SegmentQueryBackend"/>
            <Property name="SegmentQuerySampling"/>
            <Property name="SegmentQueryIntegration"/>
            <Property name="SegmentQuerySampleDistance"/>
            <Property name="SegmentQuerySampleDistanceFactor"/>
            <Property name="SegmentQueryJittering"/>
            <Property name="SegmentQueryCountImage"/>
            <Property name="SegmentQueryEarlyTermination"/>
            <Property name="SegmentQueryVulkanDevice"/>
            <Property name="SegmentQueryThreads"/>
          </PropertyGroup>
          <Property name="SegmentQueryStatistics"/>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
