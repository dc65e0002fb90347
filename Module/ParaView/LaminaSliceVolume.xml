<ServerManagerConfiguration>
  <!-- Lamina's texture-slicing volume representation for image data: ParaView's own image
       volume representation (every property of UniformGridVolumeRepresentation is inherited)
       drawn by vtkTextureSliceVolumeMapper, with the mapper's settings below. -->
  <ProxyGroup name="representations">
    <RepresentationProxy name="LaminaSliceVolumeRepresentation"
                         class="vtkTextureSliceVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         si_class="vtkSIProxy"
                         base_proxygroup="representations"
                         base_proxyname="UniformGridVolumeRepresentation">
      <Documentation short_help="Image volume drawn by texture slicing (Lamina).">
        Direct volume rendering of image data by texture slicing (Lamina's
        vtkTextureSliceVolumeMapper): view-aligned polygons textured from a 3D texture, or
        three stacks of axis-aligned 2D-texture quads. Shares the transfer functions, shading,
        cropping and isosurface values of ParaView's Volume representation. Under pvbatch or
        pvserver with several ranks, each rank draws its piece and ParaView composites the
        pieces in visibility order.
      </Documentation>
      <IntVectorProperty name="SlicingMode"
                         command="SetSlicingMode"
                         number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry text="Axis-aligned 2D" value="0" />
          <Entry text="View-aligned 3D" value="1" />
        </EnumerationDomain>
        <Documentation>
          How the volume is cut. View-aligned 3D: polygons parallel to the viewport on a lattice
          anchored at the world origin, textured from one 3D texture (or from bricks of it when
          the volume exceeds the texture memory budget). Axis-aligned 2D: three stacks of quads,
          one normal to each volume axis; each frame draws the stack most parallel to the view
          (no 3D texture; coarser near a stack switch).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SlicesPerVoxel"
                            command="SetSlicesPerVoxel"
                            number_of_elements="1"
                            default_values="1">
        <DoubleRangeDomain name="range" min="0" max="64" />
        <Documentation>
          Slices per voxel spacing along the slicing direction: 1 puts one slice per voxel (the
          smallest voxel edge), larger values oversample (more accurate, slower), smaller values
          subsample. The opacity of each slice is corrected for the length of its slab, so the
          overall opacity does not change with this setting. 0 lets the mapper choose, for
          Composite blending, the fewest slices that keep the estimated error (RMSE over the
          volume's pixels) below 2e-3; the other blend modes then take 1.
        </Documentation>
      </DoubleVectorProperty>
      <!-- Replaces the inherited BlendMode (composite, isosurface, slice) by the mapper's. -->
      <IntVectorProperty name="BlendMode"
                         override="1"
                         command="SetBlendMode"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry text="Composite" value="0" />
          <Entry text="Maximum Intensity" value="1" />
          <Entry text="Minimum Intensity" value="2" />
          <Entry text="Average Intensity" value="3" />
          <Entry text="Additive" value="4" />
          <Entry text="Isosurface" value="5" />
        </EnumerationDomain>
        <Documentation>
          How samples along a ray are combined: Composite (emission-absorption, back to front),
          Maximum / Minimum Intensity (the extreme scalar along the ray, then classified through
          the transfer functions), Average Intensity, Additive, or Isosurface (the
          IsosurfaceValues, shaded when Shade is on).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PreIntegration"
                         command="SetPreIntegration"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Pre-integrated transfer function (Composite blending of one-component data, both
          slicing modes): each slab is integrated along the scalar's linear run between its two
          ends, with the attenuation inside it, from a 2D table rebuilt only when the transfer
          function changes. Sharp transfer functions need fewer slices for the same accuracy.
          Empty-space skipping is off while it is on.
        </Documentation>
      </IntVectorProperty>
      <InputProperty name="RegionOfInterest"
                     command="SetInputConnection"
                     clean_command="RemoveRegionOfInterest"
                     port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid" />
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>
          A region of interest: only the inside of it is drawn. A pipeline object whose output is
          an unstructured grid of tetrahedra or a closed polygonal surface, in the image's data
          coordinates (e.g. a reader of a .vtu or .vtp file, a Sphere source, a Delaunay 3D).
          Under MPI every rank cuts its piece of the image by the whole region (the ranks' pieces
          of the region are gathered). None: the whole volume.
        </Documentation>
      </InputProperty>
      <DoubleVectorProperty name="StackBlendBand"
                            command="SetStackBlendBand"
                            number_of_elements="1"
                            default_values="2">
        <DoubleRangeDomain name="range" min="0" max="45" />
        <Documentation>
          Axis-aligned 2D only: the half-width in degrees of the band around a switch of stacks
          in which both stacks are drawn and their pictures mixed, so the image does not jump
          when the view crosses 45 degrees between two volume axes. 0 turns the mixing off.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaxTextureMemoryMB"
                         command="SetMaxTextureMemoryMB"
                         number_of_elements="1"
                         default_values="1024">
        <IntRangeDomain name="range" min="1" max="65536" />
        <Documentation>
          Texture memory budget in megabytes for this volume on each rank. A piece larger than
          the budget (or than the GPU's texture size limits) is drawn in bricks kept in a
          least-recently-used cache within the budget; the image is the same.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="EmptySpaceSkipping"
                         command="SetEmptySpaceSkipping"
                         number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          View-aligned 3D: do not draw the blocks of the volume that the transfer function (and
          the blend mode) leaves transparent. The image is the same; off draws every block.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="EarlyTermination"
                         command="SetEarlyTermination"
                         number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          View-aligned 3D, composite and isosurfaces: draw front to back and stop shading pixels
          whose opacity has reached 0.9999 (changes a pixel by at most 1e-4).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AutoAdjustSlices"
                         command="SetAutoAdjustSlices"
                         number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          While the camera is being moved, draw fewer slices (down to 1/16) to meet the
          interactive frame rate; the still frame is drawn at full quality.
        </Documentation>
      </IntVectorProperty>
      <!-- End of LaminaSliceVolumeRepresentation -->
    </RepresentationProxy>
  </ProxyGroup>

  <ProxyGroup name="representations">
    <Extension name="UniformGridRepresentation">
      <Documentation>
        Adds "Slice Volume" (Lamina's texture-slicing volume rendering) to the representation
        types of image data.
      </Documentation>
      <RepresentationType subproxy="SliceVolumeRepresentation" text="Slice Volume" />
      <SubProxy>
        <Proxy name="SliceVolumeRepresentation"
               proxygroup="representations"
               proxyname="LaminaSliceVolumeRepresentation" />
        <!-- The transfer functions, shading, unit distance, cropping and isosurface values are
             the Volume representation's: changing them there changes them here. The blend
             mode is this representation's own (it has modes the Volume representation lacks). -->
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="BlendMode" />
          <Exception name="VolumeRenderingMode" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Slice Volume (Lamina)">
            <Property name="SlicingMode" />
            <Property name="SlicesPerVoxel" />
            <Property name="BlendMode" exposed_name="SliceBlendMode" />
            <Property name="PreIntegration" />
            <Property name="RegionOfInterest" />
            <Property name="StackBlendBand" panel_visibility="advanced" />
            <Property name="MaxTextureMemoryMB" panel_visibility="advanced" />
            <Property name="EmptySpaceSkipping" panel_visibility="advanced" />
            <Property name="EarlyTermination" panel_visibility="advanced" />
            <Property name="AutoAdjustSlices" panel_visibility="advanced" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator"
                                       mode="visibility"
                                       property="Representation"
                                       value="Slice Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
